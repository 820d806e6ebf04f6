<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="main_in"  from="A"  to="M" numLanes="2" speed="27.78" priority="3"/>
    <edge id="ramp"     from="R0" to="M" numLanes="1" speed="22.22" priority="1"/>
    <edge id="merge"    from="M"  to="E" numLanes="3" speed="27.78" priority="3">
        <lane index="0" acceleration="true"/>
    </edge>
    <edge id="main_out" from="E"  to="B" numLanes="2" speed="27.78" priority="3"/>
</edges>
