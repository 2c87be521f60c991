<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="EscUnicycle" instantiationToken="{2aa91bb3-38b2-d2ca-06d6-4cd77aa9a0af}" description="Extremum-seeking source seeking by a unicycle: the closed loop of a scenario" generationTool="esc-fmu" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="EscUnicycle" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="true" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="LawOrder">
      <Item name="first" value="1" description="first order, condition C1 (Dürr et al. 2013)"/>
      <Item name="third" value="2" description="third order, condition C3 (exponentially convergent)"/>
      <Item name="bounded" value="3" description="bounded normalised first order: v = A sin(omega t + phi), dphi = kappa dJ / G (sampled mode)"/>
    </EnumerationType>
    <EnumerationType name="ObjectiveKind">
      <Item name="quartic" value="1" description="C1 (x-xd)^4 + C2 (y-yd)^4"/>
      <Item name="quadratic" value="2" description="C1 (x-xd)^2 + C2 (y-yd)^2"/>
      <Item name="power" value="3" description="C1 (x-xd)^m + C2 (y-yd)^m, m = objective.power"/>
      <Item name="light" value="4" description="ambient - peak exp(-shape(r^2/(2 width^2)))"/>
      <Item name="lamp" value="5" description="a lamp at lamp_height read by a photoresistor divider into an adc_bits ADC"/>
    </EnumerationType>
    <EnumerationType name="LightProfile">
      <Item name="flat-top" value="1" description="quartic near the lamp: the third-order law converges"/>
      <Item name="gaussian" value="2" description="quadratic near the lamp: use the first-order law"/>
    </EnumerationType>
    <EnumerationType name="ControlMode">
      <Item name="continuous" value="1" description="the law evaluated inside the integrator"/>
      <Item name="sampled" value="2" description="the law evaluated at control.rate_hz, commands held"/>
    </EnumerationType>
    <EnumerationType name="Quantisation">
      <Item name="truncate" value="1" description="send the command truncated toward zero, as the robot executes it"/>
      <Item name="error-feedback" value="2" description="send the nearest multiple of the quantum, carrying the remainder to the next sample"/>
    </EnumerationType>
    <EnumerationType name="RestMode">
      <Item name="off" value="1" description="the law dithers forever (the paper's behaviour)"/>
      <Item name="auto" value="2" description="come to rest once the gradient is lost in the noise, restart when the readings change"/>
    </EnumerationType>
    <EnumerationType name="Motion">
      <Item name="none" value="1" description="the source stays where it is"/>
      <Item name="step" value="2" description="the source jumps by (motion_dx, motion_dy) at motion_start"/>
      <Item name="ramp" value="3" description="the source moves at (motion_vx, motion_vy) from motion_start to motion_end"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calls that change the instance's state"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning or fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="100.0" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time" unit="s"/>
    <Enumeration name="law.order" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Velocity law: first or third order, or the bounded normalised law" declaredType="LawOrder" start="2"/>
    <Float64 name="law.a" valueReference="2" causality="parameter" variability="tunable" initial="exact" description="Dither gain a (g2 = a)" start="0.5"/>
    <Float64 name="law.c" valueReference="3" causality="parameter" variability="tunable" initial="exact" description="Feedback gain c (g1 = c J~)" start="0.5"/>
    <Float64 name="law.epsilon" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Dither period epsilon (dither frequency 2 pi kappa / epsilon)" unit="s" start="0.001"/>
    <Float64 name="law.omega" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Constant turn rate Omega of the unicycle" unit="rad/s" start="1.4"/>
    <Int32 name="law.kappa" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Integer frequency multiplier kappa (&gt;= 1)" start="1"/>
    <Float64 name="law.delay_compensation" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Delay compensation: the feedback harmonic is evaluated at t - tau_c (0: none)" unit="s" start="0.0"/>
    <Boolean name="filter.enabled" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="High-pass filter J~ = J - e h, dh/dt = J - e h" start="false"/>
    <Float64 name="filter.e" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="High-pass filter constant e" unit="rad/s" start="1.0"/>
    <Float64 name="filter.h0" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Initial filter state h(0)" start="0.0"/>
    <Enumeration name="objective.kind" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Objective field J(x, y)" declaredType="ObjectiveKind" start="1"/>
    <Float64 name="objective.c1" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Coefficient C1 of the x term" start="1.0"/>
    <Float64 name="objective.c2" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Coefficient C2 of the y term" start="1.0"/>
    <Float64 name="objective.xd" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="x of the minimiser (the lamp for light)" unit="m" start="1.0"/>
    <Float64 name="objective.yd" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="y of the minimiser (the lamp for light)" unit="m" start="-2.0"/>
    <Int32 name="objective.power" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Even power m of kind = power (2, 4, 6 or 8)" start="4"/>
    <Float64 name="objective.offset" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Constant added to J (a sensor's constant reading)" start="0.0"/>
    <Float64 name="objective.ambient" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="light: the reading far from the lamp" start="3000.0"/>
    <Float64 name="objective.peak" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="light: how far the reading falls at the lamp" start="2000.0"/>
    <Float64 name="objective.width" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="light: radius scale sigma of the lit spot" unit="m" start="0.5"/>
    <Enumeration name="objective.profile" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="light: local shape of the peak" declaredType="LightProfile" start="1"/>
    <Float64 name="measurement.noise_variance" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="Variance of the zero-mean Gaussian noise on J" start="0.0"/>
    <Float64 name="measurement.noise_sample_time" valueReference="23" causality="parameter" variability="fixed" initial="exact" description="Each noise draw is held this long (0: a new draw every sample, sampled mode)" unit="s" start="0.01"/>
    <Int32 name="measurement.seed" valueReference="24" causality="parameter" variability="fixed" initial="exact" description="Seed of the noise (&gt;= 0)" start="1"/>
    <Float64 name="measurement.delay" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Transport delay on J (J(0) is seen before it)" unit="s" start="0.0"/>
    <Float64 name="measurement.quantum" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="J is rounded to a multiple of this (0: off)" start="0.0"/>
    <Float64 name="robot.x0" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Initial x" unit="m" start="1.6"/>
    <Float64 name="robot.y0" valueReference="28" causality="parameter" variability="fixed" initial="exact" description="Initial y" unit="m" start="-1.4"/>
    <Float64 name="robot.theta0" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Initial heading" unit="rad" start="0.0"/>
    <Float64 name="robot.v_max" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="Speed limit (0: none)" unit="m/s" start="0.0"/>
    <Float64 name="robot.omega_max" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="Turn-rate limit (0: none)" unit="rad/s" start="0.0"/>
    <Float64 name="robot.v_quantum" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="Speed commands truncated to multiples of this (0: off)" unit="m/s" start="0.0"/>
    <Float64 name="robot.omega_quantum" valueReference="33" causality="parameter" variability="fixed" initial="exact" description="Turn-rate commands truncated to multiples of this (0: off)" unit="rad/s" start="0.0"/>
    <Enumeration name="control.mode" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="How the law reaches the robot" declaredType="ControlMode" start="1"/>
    <Float64 name="control.rate_hz" valueReference="35" causality="parameter" variability="fixed" initial="exact" description="Control rate of the sampled mode" unit="Hz" start="50.0"/>
    <Enumeration name="control.quantisation" valueReference="36" causality="parameter" variability="fixed" initial="exact" description="How sampled commands meet the robot's quanta" declaredType="Quantisation" start="1"/>
    <Float64 name="sim.step" valueReference="37" causality="parameter" variability="fixed" initial="exact" description="Internal step (0: epsilon/100 continuous, a tenth of the control period sampled)" unit="s" start="0.0"/>
    <Float64 name="sim.divergence_distance" valueReference="38" causality="parameter" variability="fixed" initial="exact" description="A run farther than this from the target stops as diverged" unit="m" start="100.0"/>
    <Float64 name="sim.divergence_factor" valueReference="39" causality="parameter" variability="fixed" initial="exact" description="... or farther than this many times the initial distance (never less than 0.5 m)" start="2.0"/>
    <Boolean name="use_external_objective" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="Take the measurement from the input J_external instead of the objective parameters" start="false"/>
    <Float64 name="J_external" valueReference="41" causality="input" variability="continuous" description="Measured objective supplied by the importer (used when use_external_objective)" start="0.0"/>
    <Float64 name="x" valueReference="42" causality="output" variability="continuous" initial="calculated" description="Robot x" unit="m"/>
    <Float64 name="y" valueReference="43" causality="output" variability="continuous" initial="calculated" description="Robot y" unit="m"/>
    <Float64 name="theta" valueReference="44" causality="output" variability="continuous" initial="calculated" description="Robot heading" unit="rad"/>
    <Float64 name="v" valueReference="45" causality="output" variability="continuous" initial="calculated" description="Speed applied to the robot" unit="m/s"/>
    <Float64 name="omega" valueReference="46" causality="output" variability="continuous" initial="calculated" description="Turn rate applied to the robot" unit="rad/s"/>
    <Float64 name="J" valueReference="47" causality="output" variability="continuous" initial="calculated" description="Objective at (x, y) (J_external with an external objective)"/>
    <Float64 name="J_measured" valueReference="48" causality="output" variability="continuous" initial="calculated" description="What the controller sees: delayed, noisy, quantised J"/>
    <Float64 name="h" valueReference="49" causality="output" variability="continuous" initial="calculated" description="State of the high-pass filter"/>
    <Float64 name="distance" valueReference="50" causality="output" variability="continuous" initial="calculated" description="Distance to the target (objective.xd, objective.yd)" unit="m"/>
    <Float64 name="law.speed_amplitude" valueReference="51" causality="parameter" variability="fixed" initial="exact" description="bounded: speed amplitude A (|v| &lt;= A)" unit="m/s" start="1.0"/>
    <Float64 name="law.phase_gain" valueReference="52" causality="parameter" variability="fixed" initial="exact" description="bounded: phase gain kappa, rad per normalised change of J (0: 0.3 omega)" start="0.0"/>
    <Float64 name="law.gradient_time" valueReference="53" causality="parameter" variability="fixed" initial="exact" description="bounded: time constant T_g of the running mean G of |dJ/dt|" unit="s" start="1.0"/>
    <Float64 name="law.gradient_floor" valueReference="54" causality="parameter" variability="fixed" initial="exact" description="bounded: floor G_min of G, J/s (0: none)" start="0.0"/>
    <Float64 name="measurement.sample_rate_hz" valueReference="55" causality="parameter" variability="fixed" initial="exact" description="The sensor's own rate (0: J seen continuously); each sample is held" unit="Hz" start="0.0"/>
    <Float64 name="measurement.delay_jitter" valueReference="56" causality="parameter" variability="fixed" initial="exact" description="With sample_rate_hz: each sample is delay + U(0, delay_jitter) old" unit="s" start="0.0"/>
    <Float64 name="law.increment_clip" valueReference="57" causality="parameter" variability="fixed" initial="exact" description="bounded: each change of J clipped to +-(this G dt) before it enters G and phi (0: none)" start="0.0"/>
    <Int32 name="law.order_item" valueReference="58" causality="parameter" variability="fixed" initial="exact" description="Item number of law.order (1 = first, 2 = third, 3 = bounded) for masters that ignore Enumeration variables; 0: law.order decides" start="0"/>
    <Int32 name="objective.kind_item" valueReference="59" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.kind (1 = quartic, 2 = quadratic, 3 = power, 4 = light, 5 = lamp) for masters that ignore Enumeration variables; 0: objective.kind decides" start="0"/>
    <Int32 name="objective.profile_item" valueReference="60" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.profile (1 = flat-top, 2 = gaussian) for masters that ignore Enumeration variables; 0: objective.profile decides" start="0"/>
    <Int32 name="control.mode_item" valueReference="61" causality="parameter" variability="fixed" initial="exact" description="Item number of control.mode (1 = continuous, 2 = sampled) for masters that ignore Enumeration variables; 0: control.mode decides" start="0"/>
    <Int32 name="control.quantisation_item" valueReference="62" causality="parameter" variability="fixed" initial="exact" description="Item number of control.quantisation (1 = truncate, 2 = error-feedback) for masters that ignore Enumeration variables; 0: control.quantisation decides" start="0"/>
    <Float64 name="arrival_distance" valueReference="63" causality="parameter" variability="fixed" initial="exact" description="End the run at the first integration step (external objective: control period) within this distance of the target: FMI 3.0 returns early with terminateSimulation, FMI 2.0 gives fmi2Discard with fmi2Terminated; 0: never" unit="m" start="0.0"/>
    <Enumeration name="law.rest" valueReference="64" causality="parameter" variability="fixed" initial="exact" description="Come to rest at the source and restart when it moves (sampled mode)" declaredType="RestMode" start="1"/>
    <Float64 name="law.rest_window" valueReference="65" causality="parameter" variability="fixed" initial="exact" description="rest: averaging time of the gradient test and of the rest baseline" unit="s" start="2.0"/>
    <Float64 name="law.rest_decay" valueReference="66" causality="parameter" variability="fixed" initial="exact" description="rest: time constant of the speed's decay to rest" unit="s" start="2.0"/>
    <Float64 name="objective.lamp_height" valueReference="67" causality="parameter" variability="fixed" initial="exact" description="lamp: height h of the lamp above the sensor" unit="m" start="0.33"/>
    <Float64 name="objective.lambertian_order" valueReference="68" causality="parameter" variability="fixed" initial="exact" description="lamp: Lambertian order m of the lamp (0: isotropic)" start="0.0"/>
    <Float64 name="objective.photo_gamma" valueReference="69" causality="parameter" variability="fixed" initial="exact" description="lamp: photoresistor exponent gamma, R ~ E^-gamma" start="0.7"/>
    <Float64 name="objective.divider_ratio" valueReference="70" causality="parameter" variability="fixed" initial="exact" description="lamp: divider resistor over the photoresistor's resistance below the lamp" start="3.095"/>
    <Int32 name="objective.adc_bits" valueReference="71" causality="parameter" variability="fixed" initial="exact" description="lamp: ADC resolution in bits (1 to 24)" start="12"/>
    <Enumeration name="objective.motion" valueReference="72" causality="parameter" variability="fixed" initial="exact" description="How the minimiser moves during the run (sampled mode)" declaredType="Motion" start="1"/>
    <Float64 name="objective.motion_start" valueReference="73" causality="parameter" variability="fixed" initial="exact" description="motion: when it starts (the step's time)" unit="s" start="0.0"/>
    <Float64 name="objective.motion_end" valueReference="74" causality="parameter" variability="fixed" initial="exact" description="ramp: when it stops" unit="s" start="0.0"/>
    <Float64 name="objective.motion_dx" valueReference="75" causality="parameter" variability="fixed" initial="exact" description="step: the jump along x" unit="m" start="0.0"/>
    <Float64 name="objective.motion_dy" valueReference="76" causality="parameter" variability="fixed" initial="exact" description="step: the jump along y" unit="m" start="0.0"/>
    <Float64 name="objective.motion_vx" valueReference="77" causality="parameter" variability="fixed" initial="exact" description="ramp: the velocity along x" unit="m/s" start="0.0"/>
    <Float64 name="objective.motion_vy" valueReference="78" causality="parameter" variability="fixed" initial="exact" description="ramp: the velocity along y" unit="m/s" start="0.0"/>
    <Float64 name="measurement.lag" valueReference="79" causality="parameter" variability="fixed" initial="exact" description="The sensor's first-order lag, time constant (0: none; sampled mode)" unit="s" start="0.0"/>
    <Float64 name="source_x" valueReference="81" causality="output" variability="discrete" initial="calculated" description="Estimated source x (while settling or at rest; 0 while source_known is false)" unit="m"/>
    <Float64 name="source_y" valueReference="82" causality="output" variability="discrete" initial="calculated" description="Estimated source y (0 while source_known is false)" unit="m"/>
    <Float64 name="source_radius" valueReference="83" causality="output" variability="discrete" initial="calculated" description="Radius around (source_x, source_y) that holds the source with 99 % confidence (0 while source_known is false)" unit="m"/>
    <Boolean name="at_rest" valueReference="84" causality="output" variability="discrete" initial="calculated" description="The controller is at rest at the source, sending zero velocity (law.rest = auto)"/>
    <Boolean name="source_known" valueReference="85" causality="output" variability="discrete" initial="calculated" description="source_x, source_y and source_radius hold an estimate"/>
    <Boolean name="lost" valueReference="86" causality="output" variability="discrete" initial="calculated" description="The readings keep rising while the law seeks: the source gets away faster than it follows"/>
    <Int32 name="law.rest_item" valueReference="87" causality="parameter" variability="fixed" initial="exact" description="Item number of law.rest (1 = off, 2 = auto) for masters that ignore Enumeration variables; 0: law.rest decides" start="0"/>
    <Int32 name="objective.motion_item" valueReference="88" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.motion (1 = none, 2 = step, 3 = ramp) for masters that ignore Enumeration variables; 0: objective.motion decides" start="0"/>
    <Float64 name="law.rest_resolution" valueReference="89" causality="parameter" variability="fixed" initial="exact" description="rest: settle once the gradient is this share of the steepest met (0: at the noise floor)" start="0.0"/>
    <Float64 name="pose" valueReference="80" causality="output" variability="continuous" initial="calculated" description="Robot pose [x, y, theta] (m, m, rad): the scalar outputs x, y, theta as one array">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
    <Output valueReference="45" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <Output valueReference="47" dependencies=""/>
    <Output valueReference="48" dependencies=""/>
    <Output valueReference="49" dependencies=""/>
    <Output valueReference="50" dependencies=""/>
    <Output valueReference="81" dependencies=""/>
    <Output valueReference="82" dependencies=""/>
    <Output valueReference="83" dependencies=""/>
    <Output valueReference="84" dependencies=""/>
    <Output valueReference="85" dependencies=""/>
    <Output valueReference="86" dependencies=""/>
    <Output valueReference="80" dependencies=""/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="49"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="81"/>
    <InitialUnknown valueReference="82"/>
    <InitialUnknown valueReference="83"/>
    <InitialUnknown valueReference="84"/>
    <InitialUnknown valueReference="85"/>
    <InitialUnknown valueReference="86"/>
    <InitialUnknown valueReference="80"/>
  </ModelStructure>
</fmiModelDescription>
