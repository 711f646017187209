<?xml verskon="1.0"?>
<rameno-joints version="1" name="m" limits="on">
  </rameno-joints>
