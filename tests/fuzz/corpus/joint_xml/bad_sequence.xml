<?xml version="1.0"?>
<rameno-joints version="1" name="m"><joint name="r_shoulder" sequence="abc"/></rameno-joints>
