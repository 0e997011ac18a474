<?xml version="1.0" encoding="UTF-8"?>
<!-- Scripted, non-cooperative obstacles in pure SUMO XML, against a Nash ego (the paper's 4A / 4C).
     Same scale as ../demo.rou.xml: 1 m here = 0.1 QCar-m, cars 4 m x 2 m. -->
<routes>
    <vType id="game" length="4" width="2" minGap="1" accel="10" decel="10" emergencyDecel="10"
           maxSpeed="8" sigma="0"/>
    <!-- Constant speed, ignoring right of way: sigma 0, departSpeed = maxSpeed, and all three jm*. -->
    <vType id="constant" length="4" width="2" minGap="1" accel="2.6" decel="4.5" maxSpeed="4"
           speedFactor="1" sigma="0" jmIgnoreFoeProb="1" jmIgnoreFoeSpeed="100"
           jmIgnoreJunctionFoeProb="1"/>
    <!-- Fast then brake: cruises at 6 m/s (0.6 QCar-m/s) and brakes at its decel, 10 m/s^2
         (1 QCar-m/s^2), to a lasting stop at the <stop> below. -->
    <vType id="braking" length="4" width="2" minGap="1" accel="2.6" decel="10" maxSpeed="6"
           speedFactor="1" sigma="0" jmIgnoreFoeProb="1" jmIgnoreFoeSpeed="100"
           jmIgnoreJunctionFoeProb="1"/>

    <!-- Nash ego W->E from rest, centre 10 m before its conflict with the S->N path. -->
    <vehicle id="ego" type="game" depart="0" departPos="93.6" departSpeed="0" insertionChecks="none">
        <route edges="W2C C2E"/>
        <param key="gt.controller" value="nash"/>
    </vehicle>
    <!-- S->N from 12 m before the conflict at 6 m/s; its front stops at 94.7 m on S2C_0, i.e. the
         centre 5.7 m (0.57 QCar-m) before the conflict point, and stays. -->
    <vehicle id="fast_then_brake" type="braking" depart="0" departPos="88.4" departSpeed="6"
             insertionChecks="none">
        <route edges="S2C C2N"/>
        <stop lane="S2C_0" endPos="94.7" duration="1000"/>
    </vehicle>
</routes>
