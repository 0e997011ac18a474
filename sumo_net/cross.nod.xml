<?xml version="1.0" encoding="UTF-8"?>
<!-- A single-lane 4-way unsignalised intersection at full (car) scale: 1 SUMO metre = 0.1 QCar metre.
     radius 1.0 m keeps the junction box small (stop lines 4.2 m from the centre), so that the
     paper's starts, 1.0-1.2 QCar-m = 10-12 m from the conflict point, lie on the approach lanes.
     The centre is a priority junction: unlike 'unregulated', it lets SUMO report junction collisions;
     game-controlled vehicles ignore right of way through their speed mode. -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority" radius="1.0"/>
    <node id="W" x="-100.0" y="0.0" type="dead_end"/>
    <node id="E" x="100.0" y="0.0" type="dead_end"/>
    <node id="S" x="0.0" y="-100.0" type="dead_end"/>
    <node id="N" x="0.0" y="100.0" type="dead_end"/>
</nodes>
