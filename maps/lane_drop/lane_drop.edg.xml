<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="e4" from="A"  to="Z1" numLanes="4" speed="27.78"/>
    <edge id="e2" from="Z1" to="Z2" numLanes="2" speed="27.78"/>
    <edge id="e1" from="Z2" to="B"  numLanes="1" speed="27.78"/>
</edges>
