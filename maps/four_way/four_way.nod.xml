<?xml version="1.0" encoding="UTF-8"?>
<!-- four_way: cross junction C; main road north-south (priority 2), side road west-east (priority 1). -->
<nodes>
    <node id="C" x="0" y="0" type="priority"/>
    <node id="N" x="0" y="250"/>
    <node id="S" x="0" y="-250"/>
    <node id="W" x="-250" y="0"/>
    <node id="E" x="250" y="0"/>
</nodes>
