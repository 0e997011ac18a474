<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's 4A in SUMO: a Nash ego from rest against a constant 4 m/s (0.4 QCar-m/s) obstacle
     that ignores right of way. Both centres start 10 m before their conflict point. -->
<routes>
    <vType id="game" length="4" width="2" minGap="1" accel="10" decel="10" emergencyDecel="10"
           maxSpeed="8" sigma="0"/>
    <vType id="constant" length="4" width="2" minGap="1" accel="2.6" decel="4.5" maxSpeed="4"
           speedFactor="1" sigma="0" jmIgnoreFoeProb="1" jmIgnoreFoeSpeed="100"
           jmIgnoreJunctionFoeProb="1"/>
    <vehicle id="ego" type="game" depart="0" departPos="93.6" departSpeed="0" insertionChecks="none">
        <route edges="W2C C2E"/>
        <param key="gt.controller" value="nash"/>
    </vehicle>
    <vehicle id="constant_speed" type="constant" depart="0" departPos="90.4" departSpeed="4"
             insertionChecks="none">
        <route edges="S2C C2N"/>
    </vehicle>
</routes>
