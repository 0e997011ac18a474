<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-12T12:31:00.956164+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="cross.nod.xml"/>
        <edge-files value="cross.edg.xml"/>
    </input>

    <output>
        <output-file value="cross.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-100.00,-100.00,100.00,100.00" origBoundary="-100.00,-100.00,100.00,100.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="4.69" length="4.19" shape="-1.60,4.20 -1.76,3.06 -2.25,2.25 -3.06,1.76 -4.20,1.60"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="8.40" shape="-1.60,4.20 -1.60,-4.20"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="6.45" length="8.86" shape="-1.60,4.20 -1.08,2.14 0.27,0.27 2.14,-1.08 4.20,-1.60"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="4.69" length="4.19" shape="4.20,1.60 3.06,1.76 2.25,2.25 1.76,3.06 1.60,4.20"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="8.40" shape="4.20,1.60 -4.20,1.60"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="6.45" length="1.29" shape="4.20,1.60 2.95,1.28"/>
    </edge>
    <edge id=":C_12" function="internal">
        <lane id=":C_12_0" index="0" speed="6.45" length="7.57" shape="2.95,1.28 2.14,1.08 0.27,-0.27 -1.08,-2.14 -1.60,-4.20"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="4.69" length="4.19" shape="1.60,-4.20 1.76,-3.06 2.25,-2.25 3.06,-1.76 4.20,-1.60"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="13.89" length="8.40" shape="1.60,-4.20 1.60,4.20"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="6.45" length="8.86" shape="1.60,-4.20 1.08,-2.14 -0.27,-0.27 -2.14,1.08 -4.20,1.60"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="4.69" length="4.19" shape="-4.20,-1.60 -3.06,-1.76 -2.25,-2.25 -1.76,-3.06 -1.60,-4.20"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="13.89" length="8.40" shape="-4.20,-1.60 4.20,-1.60"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="6.45" length="1.29" shape="-4.20,-1.60 -2.95,-1.28"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="6.45" length="7.57" shape="-2.95,-1.28 -2.14,-1.08 -0.27,0.27 1.08,2.14 1.60,4.20"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="2">
        <lane id="C2E_0" index="0" speed="13.89" length="95.80" shape="4.20,-1.60 100.00,-1.60"/>
    </edge>
    <edge id="C2N" from="C" to="N" priority="1">
        <lane id="C2N_0" index="0" speed="13.89" length="95.80" shape="1.60,4.20 1.60,100.00"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="1">
        <lane id="C2S_0" index="0" speed="13.89" length="95.80" shape="-1.60,-4.20 -1.60,-100.00"/>
    </edge>
    <edge id="C2W" from="C" to="W" priority="2">
        <lane id="C2W_0" index="0" speed="13.89" length="95.80" shape="-4.20,1.60 -100.00,1.60"/>
    </edge>
    <edge id="E2C" from="E" to="C" priority="2">
        <lane id="E2C_0" index="0" speed="13.89" length="95.80" shape="100.00,1.60 4.20,1.60"/>
    </edge>
    <edge id="N2C" from="N" to="C" priority="1">
        <lane id="N2C_0" index="0" speed="13.89" length="95.80" shape="-1.60,100.00 -1.60,4.20"/>
    </edge>
    <edge id="S2C" from="S" to="C" priority="1">
        <lane id="S2C_0" index="0" speed="13.89" length="95.80" shape="1.60,-100.00 1.60,-4.20"/>
    </edge>
    <edge id="W2C" from="W" to="C" priority="2">
        <lane id="W2C_0" index="0" speed="13.89" length="95.80" shape="-100.00,-1.60 -4.20,-1.60"/>
    </edge>

    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="N2C_0 E2C_0 S2C_0 W2C_0" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_12_0 :C_6_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0 :C_13_0" shape="-3.20,4.20 3.20,4.20 3.31,3.64 3.45,3.45 3.64,3.31 3.89,3.23 4.20,3.20 4.20,-3.20 3.64,-3.31 3.45,-3.45 3.31,-3.64 3.23,-3.89 3.20,-4.20 -3.20,-4.20 -3.31,-3.64 -3.45,-3.45 -3.64,-3.31 -3.89,-3.23 -4.20,-3.20 -4.20,3.20 -3.64,3.31 -3.45,3.45 -3.31,3.64 -3.23,3.89" radius="1.00">
        <request index="0"  response="000000010000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000110000" foes="111100110000" cont="0"/>
        <request index="2"  response="110111110000" foes="110111110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000000" foes="100110000111" cont="0"/>
        <request index="5"  response="111000000000" foes="111110000110" cont="1"/>
        <request index="6"  response="010000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="110000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="110000110011" foes="110000110111" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000000000000" foes="000111100110" cont="0"/>
        <request index="11" response="000000011000" foes="000110111110" cont="1"/>
    </junction>
    <junction id="E" type="dead_end" x="100.00" y="0.00" incLanes="C2E_0" intLanes="" shape="100.00,0.00 100.00,-3.20 100.00,0.00"/>
    <junction id="N" type="dead_end" x="0.00" y="100.00" incLanes="C2N_0" intLanes="" shape="0.00,100.00 3.20,100.00 0.00,100.00"/>
    <junction id="S" type="dead_end" x="0.00" y="-100.00" incLanes="C2S_0" intLanes="" shape="0.00,-100.00 -3.20,-100.00 0.00,-100.00"/>
    <junction id="W" type="dead_end" x="-100.00" y="0.00" incLanes="C2W_0" intLanes="" shape="-100.00,0.00 -100.00,3.20 -100.00,0.00"/>

    <junction id=":C_12_0" type="internal" x="2.95" y="1.28" incLanes=":C_5_0 :C_11_0 W2C_0" intLanes=":C_13_0 :C_1_0 :C_2_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0"/>
    <junction id=":C_13_0" type="internal" x="-2.95" y="-1.28" incLanes=":C_11_0 E2C_0" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0 :C_7_0 :C_8_0"/>

    <connection from="E2C" to="C2N" fromLane="0" toLane="0" via=":C_3_0" dir="r" state="M"/>
    <connection from="E2C" to="C2W" fromLane="0" toLane="0" via=":C_4_0" dir="s" state="M"/>
    <connection from="E2C" to="C2S" fromLane="0" toLane="0" via=":C_5_0" dir="l" state="m"/>
    <connection from="N2C" to="C2W" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="m"/>
    <connection from="N2C" to="C2S" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="m"/>
    <connection from="N2C" to="C2E" fromLane="0" toLane="0" via=":C_2_0" dir="l" state="m"/>
    <connection from="S2C" to="C2E" fromLane="0" toLane="0" via=":C_6_0" dir="r" state="m"/>
    <connection from="S2C" to="C2N" fromLane="0" toLane="0" via=":C_7_0" dir="s" state="m"/>
    <connection from="S2C" to="C2W" fromLane="0" toLane="0" via=":C_8_0" dir="l" state="m"/>
    <connection from="W2C" to="C2S" fromLane="0" toLane="0" via=":C_9_0" dir="r" state="M"/>
    <connection from="W2C" to="C2E" fromLane="0" toLane="0" via=":C_10_0" dir="s" state="M"/>
    <connection from="W2C" to="C2N" fromLane="0" toLane="0" via=":C_11_0" dir="l" state="m"/>

    <connection from=":C_0" to="C2W" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="C2S" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="C2E" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_3" to="C2N" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="C2W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_5" to="C2S" fromLane="0" toLane="0" via=":C_12_0" dir="l" state="m"/>
    <connection from=":C_12" to="C2S" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_6" to="C2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_7" to="C2N" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_8" to="C2W" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_9" to="C2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_10" to="C2E" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="C2N" fromLane="0" toLane="0" via=":C_13_0" dir="l" state="m"/>
    <connection from=":C_13" to="C2N" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
