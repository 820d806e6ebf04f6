<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-15 22:05:06 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="lane_drop.nod.xml"/>
        <edge-files value="lane_drop.edg.xml"/>
        <connection-files value="lane_drop.con.xml"/>
        <tllogic-files value="lane_drop.tll.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,985.00,0.00" origBoundary="0.00,0.00,985.00,0.00" projParameter="!"/>

    <edge id=":2_0" function="internal">
        <lane id=":2_0_0" index="0" speed="23.00" length="0.10" shape="100.00,-4.80 100.00,-4.80"/>
        <lane id=":2_0_1" index="1" speed="23.00" length="0.10" shape="100.00,-1.60 100.00,-1.60"/>
        <lane id=":2_0_2" index="2" speed="23.00" length="0.10" shape="100.00,1.60 100.00,1.60"/>
        <lane id=":2_0_3" index="3" speed="23.00" length="0.10" shape="100.00,4.80 100.00,4.80"/>
    </edge>
    <edge id=":3_0" function="internal">
        <lane id=":3_0_0" index="0" speed="23.00" length="0.10" shape="410.00,-4.80 410.00,-4.80"/>
        <lane id=":3_0_1" index="1" speed="23.00" length="0.10" shape="410.00,-1.60 410.00,-1.60"/>
        <lane id=":3_0_2" index="2" speed="23.00" length="0.10" shape="410.00,1.60 410.00,1.60"/>
        <lane id=":3_0_3" index="3" speed="23.00" length="0.10" shape="410.00,4.80 410.00,4.80"/>
    </edge>
    <edge id=":4_0" function="internal">
        <lane id=":4_0_0" index="0" speed="23.00" length="40.06" shape="530.00,-4.80 570.00,-1.60"/>
        <lane id=":4_0_1" index="1" speed="23.00" length="40.06" shape="530.00,-1.60 570.00,-1.60"/>
        <lane id=":4_0_2" index="2" speed="23.00" length="40.06" shape="530.00,1.60 570.00,1.60"/>
        <lane id=":4_0_3" index="3" speed="23.00" length="40.06" shape="530.00,4.80 570.00,1.60"/>
    </edge>
    <edge id=":5_0" function="internal">
        <lane id=":5_0_0" index="0" speed="23.00" length="40.03" shape="810.00,-1.60 850.00,0.00"/>
        <lane id=":5_0_1" index="1" speed="23.00" length="40.03" shape="810.00,1.60 850.00,0.00"/>
    </edge>

    <edge id="1" from="1" to="2" priority="-1" spreadType="center" length="100.00">
        <lane id="1_0" index="0" speed="23.00" length="100.00" shape="0.00,-4.80 100.00,-4.80"/>
        <lane id="1_1" index="1" speed="23.00" length="100.00" shape="0.00,-1.60 100.00,-1.60"/>
        <lane id="1_2" index="2" speed="23.00" length="100.00" shape="0.00,1.60 100.00,1.60"/>
        <lane id="1_3" index="3" speed="23.00" length="100.00" shape="0.00,4.80 100.00,4.80"/>
    </edge>
    <edge id="2" from="2" to="3" priority="-1" spreadType="center" length="310.00">
        <lane id="2_0" index="0" speed="23.00" length="310.00" shape="100.00,-4.80 410.00,-4.80"/>
        <lane id="2_1" index="1" speed="23.00" length="310.00" shape="100.00,-1.60 410.00,-1.60"/>
        <lane id="2_2" index="2" speed="23.00" length="310.00" shape="100.00,1.60 410.00,1.60"/>
        <lane id="2_3" index="3" speed="23.00" length="310.00" shape="100.00,4.80 410.00,4.80"/>
    </edge>
    <edge id="3" from="3" to="4" priority="-1" spreadType="center" length="140.00">
        <lane id="3_0" index="0" speed="23.00" length="140.00" shape="410.00,-4.80 530.00,-4.80"/>
        <lane id="3_1" index="1" speed="23.00" length="140.00" shape="410.00,-1.60 530.00,-1.60"/>
        <lane id="3_2" index="2" speed="23.00" length="140.00" shape="410.00,1.60 530.00,1.60"/>
        <lane id="3_3" index="3" speed="23.00" length="140.00" shape="410.00,4.80 530.00,4.80"/>
    </edge>
    <edge id="4" from="4" to="5" priority="-1" spreadType="center" length="280.00">
        <lane id="4_0" index="0" speed="23.00" length="280.00" shape="570.00,-1.60 810.00,-1.60"/>
        <lane id="4_1" index="1" speed="23.00" length="280.00" shape="570.00,1.60 810.00,1.60"/>
    </edge>
    <edge id="5" from="5" to="6" priority="-1" spreadType="center" length="155.00">
        <lane id="5_0" index="0" speed="23.00" length="155.00" shape="850.00,0.00 985.00,0.00"/>
    </edge>

    <tlLogic id="3" type="static" programID="0" offset="0">
        <phase duration="3600" state="GGGG"/>
    </tlLogic>

    <junction id="1" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,6.40 0.00,-6.40"/>
    <junction id="2" type="priority" x="100.00" y="0.00" incLanes="1_0 1_1 1_2 1_3" intLanes=":2_0_0 :2_0_1 :2_0_2 :2_0_3" shape="100.00,6.40 100.00,-6.40 100.00,6.40">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="3" type="traffic_light" x="410.00" y="0.00" incLanes="2_0 2_1 2_2 2_3" intLanes=":3_0_0 :3_0_1 :3_0_2 :3_0_3" shape="410.00,6.40 410.00,-6.40 410.00,6.40">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="4" type="zipper" x="550.00" y="0.00" incLanes="3_0 3_1 3_2 3_3" intLanes=":4_0_0 :4_0_1 :4_0_2 :4_0_3" shape="570.00,3.20 570.00,-3.20 530.00,-6.40 530.00,6.40" radius="20.00">
        <request index="0" response="0010" foes="0010" cont="0"/>
        <request index="1" response="0001" foes="0001" cont="0"/>
        <request index="2" response="1000" foes="1000" cont="0"/>
        <request index="3" response="0100" foes="0100" cont="0"/>
    </junction>
    <junction id="5" type="zipper" x="830.00" y="0.00" incLanes="4_0 4_1" intLanes=":5_0_0 :5_0_1" shape="850.00,1.60 850.00,-1.60 810.00,-3.20 810.00,3.20" radius="20.00">
        <request index="0" response="10" foes="10" cont="0"/>
        <request index="1" response="01" foes="01" cont="0"/>
    </junction>
    <junction id="6" type="dead_end" x="985.00" y="0.00" incLanes="5_0" intLanes="" shape="985.00,-1.60 985.00,1.60"/>

    <connection from="1" to="2" fromLane="0" toLane="0" via=":2_0_0" dir="s" state="M"/>
    <connection from="1" to="2" fromLane="1" toLane="1" via=":2_0_1" dir="s" state="M"/>
    <connection from="1" to="2" fromLane="2" toLane="2" via=":2_0_2" dir="s" state="M"/>
    <connection from="1" to="2" fromLane="3" toLane="3" via=":2_0_3" dir="s" state="M"/>
    <connection from="2" to="3" fromLane="0" toLane="0" via=":3_0_0" tl="3" linkIndex="0" dir="s" state="O"/>
    <connection from="2" to="3" fromLane="1" toLane="1" via=":3_0_1" tl="3" linkIndex="1" dir="s" state="O"/>
    <connection from="2" to="3" fromLane="2" toLane="2" via=":3_0_2" tl="3" linkIndex="2" dir="s" state="O"/>
    <connection from="2" to="3" fromLane="3" toLane="3" via=":3_0_3" tl="3" linkIndex="3" dir="s" state="O"/>
    <connection from="3" to="4" fromLane="0" toLane="0" via=":4_0_0" dir="s" state="Z"/>
    <connection from="3" to="4" fromLane="1" toLane="0" via=":4_0_1" dir="s" state="Z"/>
    <connection from="3" to="4" fromLane="2" toLane="1" via=":4_0_2" dir="s" state="Z"/>
    <connection from="3" to="4" fromLane="3" toLane="1" via=":4_0_3" dir="s" state="Z"/>
    <connection from="4" to="5" fromLane="0" toLane="0" via=":5_0_0" dir="s" state="Z"/>
    <connection from="4" to="5" fromLane="1" toLane="0" via=":5_0_1" dir="s" state="Z"/>

    <connection from=":2_0" to="2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2_0" to="2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2_0" to="2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":2_0" to="2" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":3_0" to="3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":3_0" to="3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":3_0" to="3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":3_0" to="3" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":4_0" to="4" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":4_0" to="4" fromLane="1" toLane="0" dir="s" state="M"/>
    <connection from=":4_0" to="4" fromLane="2" toLane="1" dir="s" state="M"/>
    <connection from=":4_0" to="4" fromLane="3" toLane="1" dir="s" state="M"/>
    <connection from=":5_0" to="5" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":5_0" to="5" fromLane="1" toLane="0" dir="s" state="M"/>

</net>
