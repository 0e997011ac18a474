<?xml version="1.0" encoding="UTF-8"?>
<!-- One lane each way on every arm; W-E is the priority road (it only matters to SUMO-driven traffic). -->
<edges>
    <edge id="W2C" from="W" to="C" numLanes="1" speed="13.89" priority="2"/>
    <edge id="C2E" from="C" to="E" numLanes="1" speed="13.89" priority="2"/>
    <edge id="E2C" from="E" to="C" numLanes="1" speed="13.89" priority="2"/>
    <edge id="C2W" from="C" to="W" numLanes="1" speed="13.89" priority="2"/>
    <edge id="S2C" from="S" to="C" numLanes="1" speed="13.89" priority="1"/>
    <edge id="C2N" from="C" to="N" numLanes="1" speed="13.89" priority="1"/>
    <edge id="N2C" from="N" to="C" numLanes="1" speed="13.89" priority="1"/>
    <edge id="C2S" from="C" to="S" numLanes="1" speed="13.89" priority="1"/>
</edges>
