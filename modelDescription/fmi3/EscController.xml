<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="EscController" instantiationToken="{c047bf4b-71c1-d3b7-3810-1e954fd4b280}" description="Extremum-seeking controller: measured J to unicycle speed and turn-rate commands" generationTool="esc-fmu" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="EscController" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="true" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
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
    <EnumerationType name="Quantisation">
      <Item name="truncate" value="1" description="send the command truncated toward zero, as the robot executes it"/>
      <Item name="error-feedback" value="2" description="send the nearest multiple of the quantum, carrying the remainder to the next sample"/>
    </EnumerationType>
    <EnumerationType name="RestMode">
      <Item name="off" value="1" description="the law dithers forever (the paper's behaviour)"/>
      <Item name="auto" value="2" description="come to rest once the gradient is lost in the noise, restart when the readings change"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calls that change the instance's state"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning or fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1200.0" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time" unit="s"/>
    <Enumeration name="law.order" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Velocity law: first or third order, or the bounded normalised law" declaredType="LawOrder" start="2"/>
    <Float64 name="law.a" valueReference="2" causality="parameter" variability="tunable" initial="exact" description="Dither gain a (g2 = a)" start="0.01121"/>
    <Float64 name="law.c" valueReference="3" causality="parameter" variability="tunable" initial="exact" description="Feedback gain c (g1 = c J~)" start="10.0"/>
    <Float64 name="law.epsilon" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Dither period epsilon (dither frequency 2 pi kappa / epsilon)" unit="s" start="0.2992"/>
    <Float64 name="law.omega" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Constant turn rate Omega of the unicycle" unit="rad/s" start="1.4"/>
    <Int32 name="law.kappa" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Integer frequency multiplier kappa (&gt;= 1)" start="1"/>
    <Float64 name="law.delay_compensation" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Delay compensation: the feedback harmonic is evaluated at t - tau_c (0: none)" unit="s" start="0.0"/>
    <Boolean name="filter.enabled" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="High-pass filter J~ = J - e h, dh/dt = J - e h" start="true"/>
    <Float64 name="filter.e" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="High-pass filter constant e" unit="rad/s" start="1.0"/>
    <Float64 name="filter.h0" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Initial filter state h(0)" start="0.0"/>
    <Float64 name="robot.v_max" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Speed limit (0: none)" unit="m/s" start="0.22"/>
    <Float64 name="robot.omega_max" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Turn-rate limit (0: none)" unit="rad/s" start="2.84"/>
    <Float64 name="robot.v_quantum" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Speed commands truncated to multiples of this (0: off)" unit="m/s" start="0.0"/>
    <Float64 name="robot.omega_quantum" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Turn-rate commands truncated to multiples of this (0: off)" unit="rad/s" start="0.0"/>
    <Enumeration name="control.quantisation" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="How sampled commands meet the robot's quanta" declaredType="Quantisation" start="1"/>
    <Float64 name="J" valueReference="16" causality="input" variability="continuous" description="Measured objective, sampled at each communication point" start="0.0"/>
    <Float64 name="v" valueReference="17" causality="output" variability="discrete" initial="calculated" description="Speed command for J at this communication point" unit="m/s" clocks="28"/>
    <Float64 name="omega" valueReference="18" causality="output" variability="discrete" initial="calculated" description="Turn-rate command" unit="rad/s" clocks="28"/>
    <Float64 name="h" valueReference="19" causality="output" variability="discrete" initial="calculated" description="State of the high-pass filter at this communication point" clocks="28"/>
    <Float64 name="law.speed_amplitude" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="bounded: speed amplitude A (|v| &lt;= A)" unit="m/s" start="1.0"/>
    <Float64 name="law.phase_gain" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="bounded: phase gain kappa, rad per normalised change of J (0: 0.3 omega)" start="0.0"/>
    <Float64 name="law.gradient_time" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="bounded: time constant T_g of the running mean G of |dJ/dt|" unit="s" start="1.0"/>
    <Float64 name="law.gradient_floor" valueReference="23" causality="parameter" variability="fixed" initial="exact" description="bounded: floor G_min of G, J/s (0: none)" start="0.0"/>
    <Float64 name="law.increment_clip" valueReference="24" causality="parameter" variability="fixed" initial="exact" description="bounded: each change of J clipped to +-(this G dt) before it enters G and phi (0: none)" start="0.0"/>
    <Int32 name="law.order_item" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Item number of law.order (1 = first, 2 = third, 3 = bounded) for masters that ignore Enumeration variables; 0: law.order decides" start="0"/>
    <Int32 name="control.quantisation_item" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="Item number of control.quantisation (1 = truncate, 2 = error-feedback) for masters that ignore Enumeration variables; 0: control.quantisation decides" start="0"/>
    <Float64 name="control.rate_hz" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Control rate of the sampled mode" unit="Hz" start="100.0"/>
    <Enumeration name="law.rest" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Come to rest at the source and restart when it moves (sampled mode)" declaredType="RestMode" start="1"/>
    <Float64 name="law.rest_window" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="rest: averaging time of the gradient test and of the rest baseline" unit="s" start="2.0"/>
    <Float64 name="law.rest_decay" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="rest: time constant of the speed's decay to rest" unit="s" start="2.0"/>
    <Float64 name="x" valueReference="32" causality="input" variability="continuous" description="Robot x where J was read (only the source estimate uses it)" unit="m" start="0.0"/>
    <Float64 name="y" valueReference="33" causality="input" variability="continuous" description="Robot y where J was read" unit="m" start="0.0"/>
    <Float64 name="source_x" valueReference="34" causality="output" variability="discrete" initial="calculated" description="Estimated source x (while settling or at rest; 0 while source_known is false)" unit="m"/>
    <Float64 name="source_y" valueReference="35" causality="output" variability="discrete" initial="calculated" description="Estimated source y (0 while source_known is false)" unit="m"/>
    <Float64 name="source_radius" valueReference="36" causality="output" variability="discrete" initial="calculated" description="Radius around (source_x, source_y) that holds the source with 99 % confidence (0 while source_known is false)" unit="m"/>
    <Boolean name="at_rest" valueReference="37" causality="output" variability="discrete" initial="calculated" description="The controller is at rest at the source, sending zero velocity (law.rest = auto)"/>
    <Boolean name="source_known" valueReference="38" causality="output" variability="discrete" initial="calculated" description="source_x, source_y and source_radius hold an estimate"/>
    <Boolean name="lost" valueReference="39" causality="output" variability="discrete" initial="calculated" description="The readings keep rising while the law seeks: the source gets away faster than it follows"/>
    <Int32 name="law.rest_item" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="Item number of law.rest (1 = off, 2 = auto) for masters that ignore Enumeration variables; 0: law.rest decides" start="0"/>
    <Float64 name="law.rest_resolution" valueReference="41" causality="parameter" variability="fixed" initial="exact" description="rest: settle once the gradient is this share of the steepest met (0: at the noise floor)" start="0.0"/>
    <Clock name="tick" valueReference="28" causality="input" variability="discrete" intervalVariability="fixed" description="Samples J and updates v, omega, h in Event Mode"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="17" dependencies="16 28"/>
    <Output valueReference="18" dependencies="16 28"/>
    <Output valueReference="19" dependencies="28"/>
    <Output valueReference="34" dependencies="16 32 33"/>
    <Output valueReference="35" dependencies="16 32 33"/>
    <Output valueReference="36" dependencies="16 32 33"/>
    <Output valueReference="37" dependencies="16 32 33"/>
    <Output valueReference="38" dependencies="16 32 33"/>
    <Output valueReference="39" dependencies="16 32 33"/>
    <InitialUnknown valueReference="34"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
  </ModelStructure>
</fmiModelDescription>
