<?xml version="1.0"?>
<rameno-joints version="1"