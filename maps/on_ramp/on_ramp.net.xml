<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 18:13:10 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="on_ramp.nod.xml"/>
        <edge-files value="on_ramp.edg.xml"/>
        <connection-files value="on_ramp.con.xml"/>
    </input>

    <output>
        <output-file value="on_ramp.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,-70.00,850.00,0.00" origBoundary="0.00,-70.00,850.00,0.00" projParameter="!"/>

    <edge id=":E_0" function="internal">
        <lane id=":E_0_0" index="0" speed="27.78" length="8.00" shape="546.00,-4.80 554.00,-4.80"/>
        <lane id=":E_0_1" index="1" speed="27.78" length="8.00" shape="546.00,-1.60 554.00,-1.60"/>
    </edge>
    <edge id=":M_0" function="internal">
        <lane id=":M_0_0" index="0" speed="25.00" length="3.44" shape="276.63,-8.48 277.61,-8.21 278.29,-8.06 278.99,-8.01 280.01,-8.00"/>
    </edge>
    <edge id=":M_1" function="internal">
        <lane id=":M_1_0" index="0" speed="27.78" length="3.46" shape="276.56,-4.80 280.01,-4.80"/>
        <lane id=":M_1_1" index="1" speed="27.78" length="3.46" shape="276.56,-1.60 280.01,-1.60"/>
    </edge>

    <edge id="main_in" from="A" to="M" priority="3">
        <lane id="main_in_0" index="0" speed="27.78" length="276.56" shape="0.00,-4.80 276.56,-4.80"/>
        <lane id="main_in_1" index="1" speed="27.78" length="276.56" shape="0.00,-1.60 276.56,-1.60"/>
    </edge>
    <edge id="main_out" from="E" to="B" priority="3">
        <lane id="main_out_0" index="0" speed="27.78" length="296.00" shape="554.00,-4.80 850.00,-4.80"/>
        <lane id="main_out_1" index="1" speed="27.78" length="296.00" shape="554.00,-1.60 850.00,-1.60"/>
    </edge>
    <edge id="merge" from="M" to="E" priority="3">
        <lane id="merge_0" index="0" speed="27.78" length="265.99" acceleration="1" shape="280.01,-8.00 546.00,-8.00"/>
        <lane id="merge_1" index="1" speed="27.78" length="265.99" shape="280.01,-4.80 546.00,-4.80"/>
        <lane id="merge_2" index="2" speed="27.78" length="265.99" shape="280.01,-1.60 546.00,-1.60"/>
    </edge>
    <edge id="ramp" from="R0" to="M" priority="1">
        <lane id="ramp_0" index="0" speed="22.22" length="225.19" shape="60.45,-71.54 276.63,-8.48"/>
    </edge>

    <junction id="A" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-6.40"/>
    <junction id="B" type="dead_end" x="850.00" y="0.00" incLanes="main_out_0 main_out_1" intLanes="" shape="850.00,-6.40 850.00,0.00"/>
    <junction id="E" type="priority" x="550.00" y="0.00" incLanes="merge_0 merge_1 merge_2" intLanes=":E_0_0 :E_0_1" shape="554.00,0.00 554.00,-6.40 550.97,-7.23 549.03,-8.77 547.79,-9.36 546.00,-9.60 546.00,0.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="M" type="priority" x="300.00" y="0.00" incLanes="ramp_0 main_in_0 main_in_1" intLanes=":M_0_0 :M_1_0 :M_1_1" shape="280.01,0.00 280.01,-9.60 278.91,-9.62 278.52,-9.65 278.14,-9.73 277.68,-9.84 277.07,-10.02 276.18,-6.95 276.56,-6.40 276.56,0.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="R0" type="dead_end" x="60.00" y="-70.00" incLanes="" intLanes="" shape="60.00,-70.00 60.90,-73.07"/>

    <connection from="main_in" to="merge" fromLane="0" toLane="1" via=":M_1_0" dir="s" state="M"/>
    <connection from="main_in" to="merge" fromLane="1" toLane="2" via=":M_1_1" dir="s" state="M"/>
    <connection from="merge" to="main_out" fromLane="1" toLane="0" via=":E_0_0" dir="s" state="M"/>
    <connection from="merge" to="main_out" fromLane="2" toLane="1" via=":E_0_1" dir="s" state="M"/>
    <connection from="ramp" to="merge" fromLane="0" toLane="0" via=":M_0_0" dir="s" state="M"/>

    <connection from=":E_0" to="main_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":E_0" to="main_out" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":M_0" to="merge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":M_1" to="merge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":M_1" to="merge" fromLane="1" toLane="2" dir="s" state="M"/>

</net>
