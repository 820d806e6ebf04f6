<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane drop 4 -> 2 -> 1: zipper merges at Z1 (pairs 0,1 and 2,3) and Z2 (pair 0,1). -->
<nodes>
    <node id="A"  x="0.0"   y="0.0"/>
    <node id="Z1" x="400.0" y="0.0" type="zipper"/>
    <node id="Z2" x="600.0" y="0.0" type="zipper"/>
    <node id="B"  x="900.0" y="0.0"/>
</nodes>
