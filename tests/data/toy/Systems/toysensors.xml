<?xml version="1.0"?>
<!-- Sensors of the toy aircraft (written for ftma's tests): an accelerometer away from the
     CG and turned, a gyro, a magnetometer, a lagged, biased and quantised sensor, delayed ones
     (frames and seconds), and noisy ones (noise is compared between the executors, not with JSBSim). -->
<system name="toy sensors">
 <channel name="sensors">
  <accelerometer name="test/accel-z">
   <axis>Z</axis>
   <location unit="IN"> <x> 40 </x> <y> 20 </y> <z> -10 </z> </location>
   <orientation unit="DEG"> <roll> 5 </roll> <pitch> -10 </pitch> <yaw> 15 </yaw> </orientation>
  </accelerometer>
  <accelerometer name="test/accel-x">
   <axis>X</axis>
   <location unit="M"> <x> 3 </x> <y> 0 </y> <z> 0.5 </z> </location>
  </accelerometer>
  <gyro name="test/gyro-y">
   <axis>Y</axis>
   <orientation unit="DEG"> <roll> 0 </roll> <pitch> 0 </pitch> <yaw> 30 </yaw> </orientation>
   <lag> 20 </lag>
  </gyro>
  <magnetometer name="test/mag-x">
   <axis>X</axis>
   <location unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </magnetometer>
  <sensor name="test/alpha-sensor">
   <input>aero/alpha-deg</input>
   <lag> 8 </lag>
   <gain> 2 </gain>
   <bias> 0.25 </bias>
   <quantization> <bits> 10 </bits> <min> -20 </min> <max> 20 </max> </quantization>
  </sensor>
  <!-- Delays as JSBSim reads them: no type is seconds (0.05 s: 6 frames), as is type="time";
       an N-frame delay line returns what went in N - 1 frames before. -->
  <sensor name="test/q-delay-default">
   <input>velocities/q-rad_sec</input>
   <delay> 0.05 </delay>
  </sensor>
  <actuator name="test/q-delay-actuator">
   <input>velocities/q-rad_sec</input>
   <delay type="time"> 0.1 </delay>
  </actuator>
  <switch name="test/q-delay-switch">
   <default value="velocities/q-rad_sec"/>
   <delay type="frames"> 4 </delay>
  </switch>
  <sensor name="test/q-delayed">
   <input>velocities/q-rad_sec</input>
   <delay type="frames"> 6 </delay>
   <clipto> <min> -0.001 </min> <max> 0.001 </max> </clipto>
  </sensor>
  <sensor name="test/noisy-gauss">
   <input>aero/alpha-deg</input>
   <noise variation="ABSOLUTE" distribution="GAUSSIAN"> 0.5 </noise>
  </sensor>
  <sensor name="test/noisy-uniform">
   <input>velocities/vt-fps</input>
   <noise variation="PERCENT"> 0.01 </noise>
   <drift_rate> 0.1 </drift_rate>
  </sensor>
  <summer>
   <input>test/accel-x</input>
   <output>test/unnamed-sum</output>
  </summer>
 </channel>
</system>
