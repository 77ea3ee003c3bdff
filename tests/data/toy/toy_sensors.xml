<?xml version="1.0"?>
<!-- A small made-up test aircraft (written for ftma's tests; not a real airplane):
     linear lift, parabolic drag, static stability, one turbine, one FCS system; and sensors. -->
<fdm_config name="toy-sensors" version="2.0" release="ALPHA">
 <metrics>
  <wingarea unit="FT2"> 200 </wingarea>
  <wingspan unit="FT"> 30 </wingspan>
  <chord unit="FT"> 7 </chord>
  <location name="AERORP" unit="IN"> <x> 100 </x> <y> 0 </y> <z> 0 </z> </location>
  <location name="EYEPOINT" unit="IN"> <x> 40 </x> <y> 0 </y> <z> 20 </z> </location>
  <location name="VRP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
 </metrics>
 <mass_balance>
  <ixx unit="SLUG*FT2"> 5000 </ixx>
  <iyy unit="SLUG*FT2"> 20000 </iyy>
  <izz unit="SLUG*FT2"> 24000 </izz>
  <emptywt unit="LBS"> 9000 </emptywt>
  <location name="CG" unit="IN"> <x> 95 </x> <y> 0 </y> <z> 0 </z> </location>
 </mass_balance>
 <ground_reactions>
  <contact type="BOGEY" name="NOSE"> <location unit="IN"> <x> 20 </x> <y> 0 </y> <z> -40 </z> </location> </contact>
 </ground_reactions>
 <propulsion>
  <engine file="toyjet">
   <feed>0</feed>
   <thruster file="direct">
    <location unit="IN"> <x> 200 </x> <y> 0 </y> <z> 0 </z> </location>
    <orient unit="DEG"> <roll> 0 </roll> <pitch> 0 </pitch> <yaw> 0 </yaw> </orient>
   </thruster>
  </engine>
  <tank type="FUEL">
   <location unit="IN"> <x> 95 </x> <y> 0 </y> <z> 0 </z> </location>
   <capacity unit="LBS"> 2000 </capacity>
   <contents unit="LBS"> 1000 </contents>
  </tank>
 </propulsion>
 <system file="toyfcs"/>
 <system file="toysensors"/>
 <aerodynamics>
  <axis name="LIFT">
   <function name="aero/coefficient/CL">
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <sum> <value>0.1</value> <product> <value>5.0</value> <property>aero/alpha-rad</property> </product> </sum>
    </product>
   </function>
   <function name="aero/coefficient/CLde">
    <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>fcs/elevator-pos-rad</property> <value>0.4</value> </product>
   </function>
  </axis>
  <axis name="DRAG">
   <function name="aero/coefficient/CD">
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <sum> <value>0.02</value> <product> <value>0.06</value> <property>aero/cl-squared</property> </product> </sum>
    </product>
   </function>
  </axis>
  <axis name="SIDE">
   <function name="aero/coefficient/CYb">
    <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>aero/beta-rad</property> <value>-0.8</value> </product>
   </function>
  </axis>
  <axis name="ROLL">
   <function name="aero/coefficient/Clp">
    <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>metrics/bw-ft</property> <property>aero/bi2vel</property> <property>velocities/p-aero-rad_sec</property> <value>-0.4</value> </product>
   </function>
   <function name="aero/coefficient/Clda">
    <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>metrics/bw-ft</property> <property>fcs/left-aileron-pos-rad</property> <value>0.1</value> </product>
   </function>
  </axis>
  <axis name="PITCH">
   <function name="aero/coefficient/Cm">
    <product>
     <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>metrics/cbarw-ft</property>
     <table>
      <independentVar lookup="row">aero/alpha-rad</independentVar>
      <independentVar lookup="column">fcs/elevator-pos-rad</independentVar>
      <tableData>
              -0.3    0.0    0.3
        -0.2  0.62    0.5   0.38
         0.0  0.12    0.0  -0.12
         0.4 -0.68   -0.8  -0.92
      </tableData>
     </table>
    </product>
   </function>
   <function name="aero/coefficient/Cmq">
    <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>metrics/cbarw-ft</property> <property>aero/ci2vel</property> <property>velocities/q-aero-rad_sec</property> <value>-12</value> </product>
   </function>
  </axis>
  <axis name="YAW">
   <function name="aero/coefficient/Cnb">
    <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>metrics/bw-ft</property> <property>aero/beta-rad</property> <value>0.1</value> </product>
   </function>
   <function name="aero/coefficient/Cnr">
    <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>metrics/bw-ft</property> <property>aero/bi2vel</property> <property>velocities/r-aero-rad_sec</property> <value>-0.2</value> </product>
   </function>
   <function name="aero/coefficient/Cndr">
    <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property> <property>metrics/bw-ft</property> <property>fcs/rudder-pos-rad</property> <value>-0.08</value> </product>
   </function>
  </axis>
 </aerodynamics>
</fdm_config>
