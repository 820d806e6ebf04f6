<?xml version="1.0" encoding="UTF-8"?>
<!-- Flow's edge lengths override the geometry (the zipper radii shorten edges 3, 4 and 5). -->
<edges>
    <edge id="1" from="1" to="2" numLanes="4" speed="23" length="100" spreadType="center"/>
    <edge id="2" from="2" to="3" numLanes="4" speed="23" length="310" spreadType="center"/>
    <edge id="3" from="3" to="4" numLanes="4" speed="23" length="140" spreadType="center"/>
    <edge id="4" from="4" to="5" numLanes="2" speed="23" length="280" spreadType="center"/>
    <edge id="5" from="5" to="6" numLanes="1" speed="23" length="155" spreadType="center"/>
</edges>
