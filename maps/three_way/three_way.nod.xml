<?xml version="1.0" encoding="UTF-8"?>
<!-- three_way: T junction C; main road west-east (priority 2), minor road from the south (priority 1). -->
<nodes>
    <node id="C" x="0" y="0" type="priority"/>
    <node id="W" x="-250" y="0"/>
    <node id="E" x="250" y="0"/>
    <node id="S" x="0" y="-250"/>
</nodes>
