<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 18:13:09 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="lane_drop.nod.xml"/>
        <edge-files value="lane_drop.edg.xml"/>
        <connection-files value="lane_drop.con.xml"/>
    </input>

    <output>
        <output-file value="lane_drop.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,900.00,0.00" origBoundary="0.00,0.00,900.00,0.00" projParameter="!"/>

    <edge id=":Z1_0" function="internal">
        <lane id=":Z1_0_0" index="0" speed="27.78" length="9.12" shape="396.00,-11.20 398.69,-10.20 400.00,-8.00 401.31,-5.80 404.00,-4.80"/>
        <lane id=":Z1_0_1" index="1" speed="27.78" length="9.12" shape="396.00,-8.00 398.46,-7.50 400.00,-6.40 401.54,-5.30 404.00,-4.80"/>
        <lane id=":Z1_0_2" index="2" speed="27.78" length="9.12" shape="396.00,-4.80 398.46,-4.30 400.00,-3.20 401.54,-2.10 404.00,-1.60"/>
        <lane id=":Z1_0_3" index="3" speed="27.78" length="9.12" shape="396.00,-1.60 404.00,-1.60"/>
    </edge>
    <edge id=":Z2_0" function="internal">
        <lane id=":Z2_0_0" index="0" speed="27.78" length="8.40" shape="596.00,-4.80 598.46,-4.30 600.00,-3.20 601.54,-2.10 604.00,-1.60"/>
        <lane id=":Z2_0_1" index="1" speed="27.78" length="8.40" shape="596.00,-1.60 604.00,-1.60"/>
    </edge>

    <edge id="e1" from="Z2" to="B" priority="-1">
        <lane id="e1_0" index="0" speed="27.78" length="296.00" shape="604.00,-1.60 900.00,-1.60"/>
    </edge>
    <edge id="e2" from="Z1" to="Z2" priority="-1">
        <lane id="e2_0" index="0" speed="27.78" length="192.00" shape="404.00,-4.80 596.00,-4.80"/>
        <lane id="e2_1" index="1" speed="27.78" length="192.00" shape="404.00,-1.60 596.00,-1.60"/>
    </edge>
    <edge id="e4" from="A" to="Z1" priority="-1">
        <lane id="e4_0" index="0" speed="27.78" length="396.00" shape="0.00,-11.20 396.00,-11.20"/>
        <lane id="e4_1" index="1" speed="27.78" length="396.00" shape="0.00,-8.00 396.00,-8.00"/>
        <lane id="e4_2" index="2" speed="27.78" length="396.00" shape="0.00,-4.80 396.00,-4.80"/>
        <lane id="e4_3" index="3" speed="27.78" length="396.00" shape="0.00,-1.60 396.00,-1.60"/>
    </edge>

    <junction id="A" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-12.80"/>
    <junction id="B" type="dead_end" x="900.00" y="0.00" incLanes="e1_0" intLanes="" shape="900.00,-3.20 900.00,0.00"/>
    <junction id="Z1" type="zipper" x="400.00" y="0.00" incLanes="e4_0 e4_1 e4_2 e4_3" intLanes=":Z1_0_0 :Z1_0_1 :Z1_0_2 :Z1_0_3" shape="404.00,0.00 404.00,-6.40 401.98,-6.87 400.79,-8.06 399.21,-11.14 398.02,-12.33 396.00,-12.80 396.00,0.00">
        <request index="0" response="0010" foes="0010" cont="0"/>
        <request index="1" response="0001" foes="0001" cont="0"/>
        <request index="2" response="1000" foes="1000" cont="0"/>
        <request index="3" response="0100" foes="0100" cont="0"/>
    </junction>
    <junction id="Z2" type="zipper" x="600.00" y="0.00" incLanes="e2_0 e2_1" intLanes=":Z2_0_0 :Z2_0_1" shape="604.00,0.00 604.00,-3.20 600.97,-4.03 599.03,-5.57 597.79,-6.16 596.00,-6.40 596.00,0.00">
        <request index="0" response="10" foes="10" cont="0"/>
        <request index="1" response="01" foes="01" cont="0"/>
    </junction>

    <connection from="e2" to="e1" fromLane="0" toLane="0" via=":Z2_0_0" dir="s" state="Z"/>
    <connection from="e2" to="e1" fromLane="1" toLane="0" via=":Z2_0_1" dir="s" state="Z"/>
    <connection from="e4" to="e2" fromLane="0" toLane="0" via=":Z1_0_0" dir="s" state="Z"/>
    <connection from="e4" to="e2" fromLane="1" toLane="0" via=":Z1_0_1" dir="s" state="Z"/>
    <connection from="e4" to="e2" fromLane="2" toLane="1" via=":Z1_0_2" dir="s" state="Z"/>
    <connection from="e4" to="e2" fromLane="3" toLane="1" via=":Z1_0_3" dir="s" state="Z"/>

    <connection from=":Z1_0" to="e2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":Z1_0" to="e2" fromLane="1" toLane="0" dir="s" state="M"/>
    <connection from=":Z1_0" to="e2" fromLane="2" toLane="1" dir="s" state="M"/>
    <connection from=":Z1_0" to="e2" fromLane="3" toLane="1" dir="s" state="M"/>
    <connection from=":Z2_0" to="e1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":Z2_0" to="e1" fromLane="1" toLane="0" dir="s" state="M"/>

</net>
