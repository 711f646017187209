<?xml version="1.0" encoding="UTF-8"?>
<!-- rameno joint description (docs/SHOULDER.md): frames, sequences, ranges in degrees, dynamic stiffness -->
<rameno-joints version="1" name="model1" limits="on" mirror="on">
  <description>Shoulder model 1 of Stepan (2009) §8.3.8, §9.3.2: rotation limits of §8.2 and every dependency of tables 8.1-8.11.</description>
  <joint name="r_sternoclavicular" sequence="xzy">
    <comment>clavicle (§8.1.2): x along the clavicle, z = x × vertical, y = z × x</comment>
    <frame>
      <axis name="x"><vector><from joint="r_acromioclavicular"/><to joint="r_sternoclavicular"/></vector></axis>
      <axis name="z"><cross><axis ref="x"/><direction>0 1 0</direction></cross></axis>
      <axis name="y"><cross><axis ref="z"/><axis ref="x"/></cross></axis>
    </frame>
    <dof axis="x" lower-deg="-30" upper-deg="0">
      <meaning>axial rotation: the rotation of arm elevation (posterior rotation of the clavicle) -</meaning>
      <dependency name="SCx" on="r_sternoclavicular.x" source="table 8.1">
        <keys>0 0.1 0.95 1</keys>
        <values>0.1 1 1 0.5</values>
      </dependency>
      <dependency name="SCz" on="r_sternoclavicular.z" source="table 8.2">
        <keys>0 0.1 0.25 1</keys>
        <values>1 1 0.2 0.2</values>
      </dependency>
      <dependency name="GHx" on="r_shoulder.x" source="table 8.3">
        <keys>0 0.58 0.75 1</keys>
        <values>0.1 0.1 1 1</values>
      </dependency>
      <dependency name="GHz" on="r_shoulder.z" source="table 8.4">
        <keys>0 0.58 0.75 1</keys>
        <values>0.1 0.1 1 1</values>
      </dependency>
      <result>SCx AND (SCz OR GHx OR GHz)</result>
    </dof>
    <dof axis="z" lower-deg="-45" upper-deg="15">
      <meaning>depression + / elevation -</meaning>
      <dependency name="SCz" on="r_sternoclavicular.z" source="table 8.6">
        <keys>0 0.2 0.9 1</keys>
        <values>0.1 1 1 0.1</values>
      </dependency>
    </dof>
    <dof axis="y" lower-deg="-15" upper-deg="45">
      <meaning>protraction + / retraction -</meaning>
      <dependency name="SCy" on="r_sternoclavicular.y" source="table 8.5">
        <keys>0 0.1 0.8 1</keys>
        <values>0.1 1 1 0.1</values>
      </dependency>
    </dof>
  </joint>
  <joint name="r_acromioclavicular" sequence="xzy">
    <comment>scapula (§8.1.2, fig. 8.2): x = AC-&gt;TS, z normal to the plane AC-TS-AI, y = z × x</comment>
    <frame>
      <axis name="x"><vector><from joint="r_acromioclavicular"/><to site="r_trigonum_spinae"/></vector></axis>
      <axis name="z"><cross><vector><from joint="r_acromioclavicular"/><to site="r_angulus_inferior"/></vector><vector><from joint="r_acromioclavicular"/><to site="r_trigonum_spinae"/></vector></cross></axis>
      <axis name="y"><cross><axis ref="z"/><axis ref="x"/></cross></axis>
    </frame>
    <dof axis="x" lower-deg="-15" upper-deg="15">
      <meaning>anterior tilt + / posterior tilt - (about the spine of the scapula)</meaning>
      <dependency name="ACx" on="r_acromioclavicular.x" source="table 8.7">
        <keys>0 0.2 0.8 1</keys>
        <values>0.1 0.5 0.5 0.1</values>
      </dependency>
    </dof>
    <dof axis="z" lower-deg="-30" upper-deg="0">
      <meaning>upward rotation of the scapula - / downward rotation +</meaning>
      <dependency name="ACz" on="r_acromioclavicular.z" source="table 8.9">
        <keys>0 0.2 0.9 1</keys>
        <values>0.1 0.5 0.5 0.3</values>
      </dependency>
      <dependency name="SCz" on="r_sternoclavicular.z" source="table 8.2">
        <keys>0 0.1 0.25 1</keys>
        <values>1 1 0.2 0.2</values>
      </dependency>
      <dependency name="GHx" on="r_shoulder.x" source="table 8.3">
        <keys>0 0.58 0.75 1</keys>
        <values>0.1 0.1 1 1</values>
      </dependency>
      <dependency name="GHz" on="r_shoulder.z" source="table 8.4">
        <keys>0 0.58 0.75 1</keys>
        <values>0.1 0.1 1 1</values>
      </dependency>
      <result>ACz AND (SCz OR GHx OR GHz)</result>
    </dof>
    <dof axis="y" lower-deg="0" upper-deg="15">
      <meaning>opening of the clavicle-scapula angle + (protraction of the scapula)</meaning>
      <dependency name="ACy" on="r_acromioclavicular.y" source="table 8.8">
        <keys>0 0.8 1</keys>
        <values>0.5 0.5 0.1</values>
      </dependency>
    </dof>
  </joint>
  <joint name="r_shoulder" sequence="yzx">
    <comment>humerus (§8.1.2): y along the humerus, z normal to the plane GH-EM-EL, x = y × z</comment>
    <frame>
      <axis name="y"><vector><from joint="r_elbow"/><to joint="r_shoulder"/></vector></axis>
      <axis name="z"><cross><vector><from joint="r_shoulder"/><to site="r_elbow_med"/></vector><vector><from joint="r_shoulder"/><to site="r_elbow_lat"/></vector></cross></axis>
      <axis name="x"><cross><axis ref="y"/><axis ref="z"/></cross></axis>
    </frame>
    <dof axis="y" lower-deg="-90" upper-deg="95">
      <meaning>internal rotation + / external rotation -</meaning>
      <dependency name="GHy" on="r_shoulder.y" source="table 8.11">
        <keys>0 0.1 0.9 1</keys>
        <values>0.1 1 1 0.1</values>
      </dependency>
    </dof>
    <dof axis="z" lower-deg="-60" upper-deg="120">
      <meaning>abduction + / adduction -</meaning>
      <dependency name="GHxz" on="r_shoulder.x r_shoulder.z" source="table 8.10">
        <keys>0 0.05 0.2 0.333 0.5 0.58 0.95 1</keys>
        <keys>0 0.05 0.3 0.35 0.75 0.95 1</keys>
        <values>
          0.05 0.05 0.1 0.1 0.1 0.1 0.1
          0.05 0.05 0.1 0.5 0.5 0.5 0.1
          0.05 0.05 0.5 1 1 1 0.1
          0.05 0.2 0.5 1 1 1 0.1
          0.1 0.5 0.8 1 1 1 0.1
          0.1 1 1 1 1 1 0.1
          0.1 1 1 1 1 1 0.1
          0.1 0.1 0.1 0.1 0.1 0.1 0.1
        </values>
      </dependency>
    </dof>
    <dof axis="x" lower-deg="-45" upper-deg="90">
      <meaning>flexion + / extension -</meaning>
      <dependency name="GHxz" on="r_shoulder.x r_shoulder.z" source="table 8.10">
        <keys>0 0.05 0.2 0.333 0.5 0.58 0.95 1</keys>
        <keys>0 0.05 0.3 0.35 0.75 0.95 1</keys>
        <values>
          0.05 0.05 0.1 0.1 0.1 0.1 0.1
          0.05 0.05 0.1 0.5 0.5 0.5 0.1
          0.05 0.05 0.5 1 1 1 0.1
          0.05 0.2 0.5 1 1 1 0.1
          0.1 0.5 0.8 1 1 1 0.1
          0.1 1 1 1 1 1 0.1
          0.1 1 1 1 1 1 0.1
          0.1 0.1 0.1 0.1 0.1 0.1 0.1
        </values>
      </dependency>
    </dof>
  </joint>
</rameno-joints>
