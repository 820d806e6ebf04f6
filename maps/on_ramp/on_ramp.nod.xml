<?xml version="1.0" encoding="UTF-8"?>
<!-- On-ramp: 2-lane freeway A-M (300 m), merge section M-E with an acceleration lane (250 m),
     downstream E-B (300 m); the 1-lane ramp R0-M (250 m) joins the acceleration lane from the right. -->
<nodes>
    <node id="A"  x="0.0"   y="0.0"/>
    <node id="R0" x="60.0"  y="-70.0"/>
    <node id="M"  x="300.0" y="0.0" type="priority"/>
    <node id="E"  x="550.0" y="0.0" type="priority"/>
    <node id="B"  x="850.0" y="0.0"/>
</nodes>
