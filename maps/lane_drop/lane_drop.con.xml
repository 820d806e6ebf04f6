<?xml version="1.0" encoding="UTF-8"?>
<!-- SUMO 1.15 zipper links must merge exactly two lanes into one. -->
<connections>
    <connection from="e4" to="e2" fromLane="0" toLane="0"/>
    <connection from="e4" to="e2" fromLane="1" toLane="0"/>
    <connection from="e4" to="e2" fromLane="2" toLane="1"/>
    <connection from="e4" to="e2" fromLane="3" toLane="1"/>
    <connection from="e2" to="e1" fromLane="0" toLane="0"/>
    <connection from="e2" to="e1" fromLane="1" toLane="0"/>
</connections>
