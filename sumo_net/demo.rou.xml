<?xml version="1.0" encoding="UTF-8"?>
<!-- Full scale: 1 m here = 0.1 m on the QCar (the plugin's default scale, 10). Cars are 4 m x 2 m
     (the QCar's 0.4 m x 0.2 m); accel/decel 10 m/s^2 are the game's +/-1 m/s^2.
     departPos is the front bumper: the game cars' centres start 10 m (1.0 QCar-m) before the
     point where their paths cross. Driving on the right, that point lies 5.8 m past the end of the
     95.8 m approach lane for W->E but only 2.6 m past it for S->N:
     W->E departPos = 95.8 + 5.8 - 10 + 4/2 = 93.6; S->N departPos = 95.8 + 2.6 - 10 + 4/2 = 90.4. -->
<routes>
    <vType id="game" length="4" width="2" minGap="1" accel="10" decel="10" emergencyDecel="10"
           maxSpeed="8" sigma="0">
    </vType>
    <!-- Background obstacle at a constant 4 m/s that ignores right of way (all three jm* needed). -->
    <vType id="constant" length="4" width="2" minGap="1" accel="2.6" decel="4.5" maxSpeed="4"
           speedFactor="1" sigma="0" jmIgnoreFoeProb="1" jmIgnoreFoeSpeed="100"
           jmIgnoreJunctionFoeProb="1"/>
    <!-- Ordinary SUMO traffic. -->
    <vType id="car" length="4" width="2" minGap="2.5" accel="2.6" decel="4.5" maxSpeed="6"
           speedFactor="1" sigma="0"/>

    <route id="WE" edges="W2C C2E"/>
    <route id="SN" edges="S2C C2N"/>
    <route id="EW" edges="E2C C2W"/>
    <route id="NS" edges="N2C C2S"/>

    <!-- The Stackelberg pair of the paper's case 2A, both from rest. -->
    <vehicle id="gt_leader" type="game" route="WE" depart="0" departPos="93.6" departSpeed="0"
             insertionChecks="none">
        <param key="gt.controller" value="stackelberg"/>
        <param key="gt.role" value="leader"/>
    </vehicle>
    <vehicle id="gt_follower" type="game" route="SN" depart="0" departPos="90.4" departSpeed="0"
             insertionChecks="none">
        <param key="gt.controller" value="stackelberg"/>
        <param key="gt.role" value="follower"/>
    </vehicle>
    <!-- A non-cooperative obstacle crossing the follower's path later, and normal traffic. -->
    <vehicle id="bg_constant" type="constant" route="EW" depart="2" departPos="40" departSpeed="4"/>
    <vehicle id="bg_car" type="car" route="NS" depart="12" departSpeed="max"/>
</routes>
