<?xml version="1.0" encoding="UTF-8"?>
<!-- Flow's BottleneckNetwork (flow/networks/bottleneck.py, scaling 1): 4 lanes -> 2 -> 1 with zipper merges. -->
<nodes>
    <node id="1" x="0.0"   y="0.0"/>
    <node id="2" x="100.0" y="0.0"/>
    <node id="3" x="410.0" y="0.0" type="traffic_light"/>
    <node id="4" x="550.0" y="0.0" type="zipper" radius="20"/>
    <node id="5" x="830.0" y="0.0" type="zipper" radius="20"/>
    <node id="6" x="985.0" y="0.0"/>
</nodes>
