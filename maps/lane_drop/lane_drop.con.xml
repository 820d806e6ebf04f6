<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane i -> floor(i / 2) at both merges (Flow's specify_connections). -->
<connections>
    <connection from="3" to="4" fromLane="0" toLane="0"/>
    <connection from="3" to="4" fromLane="1" toLane="0"/>
    <connection from="3" to="4" fromLane="2" toLane="1"/>
    <connection from="3" to="4" fromLane="3" toLane="1"/>
    <connection from="4" to="5" fromLane="0" toLane="0"/>
    <connection from="4" to="5" fromLane="1" toLane="0"/>
</connections>
