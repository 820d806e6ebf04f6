<?xml version="1.0" encoding="UTF-8"?>
<!-- merge_0 (the acceleration lane) has no outgoing connection: a dead end, ramp vehicles must change left. -->
<connections>
    <connection from="main_in" to="merge" fromLane="0" toLane="1"/>
    <connection from="main_in" to="merge" fromLane="1" toLane="2"/>
    <connection from="ramp"    to="merge" fromLane="0" toLane="0"/>
    <connection from="merge" to="main_out" fromLane="1" toLane="0"/>
    <connection from="merge" to="main_out" fromLane="2" toLane="1"/>
</connections>
