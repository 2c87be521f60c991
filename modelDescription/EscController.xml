<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="EscController" guid="{86bd42a6-7104-bfe4-a10f-ba91d5d52dbd}" description="Extremum-seeking controller: measured J to unicycle speed and turn-rate commands" generationTool="esc-fmu" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="EscController" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="LawOrder">
      <Enumeration>
        <Item name="first" value="1" description="first order, condition C1 (Dürr et al. 2013)"/>
        <Item name="third" value="2" description="third order, condition C3 (exponentially convergent)"/>
        <Item name="bounded" value="3" description="bounded normalised first order: v = A sin(omega t + phi), dphi = kappa dJ / G (sampled mode)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Quantisation">
      <Enumeration>
        <Item name="truncate" value="1" description="send the command truncated toward zero, as the robot executes it"/>
        <Item name="error-feedback" value="2" description="send the nearest multiple of the quantum, carrying the remainder to the next sample"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="RestMode">
      <Enumeration>
        <Item name="off" value="1" description="the law dithers forever (the paper's behaviour)"/>
        <Item name="auto" value="2" description="come to rest once the gradient is lost in the noise, restart when the readings change"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calls that change the instance's state"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning or fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1200.0" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="law.order" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Velocity law: first or third order, or the bounded normalised law">
      <Enumeration declaredType="LawOrder" start="2"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="law.a" valueReference="2" causality="parameter" variability="tunable" initial="exact" description="Dither gain a (g2 = a)">
      <Real start="0.01121"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="law.c" valueReference="3" causality="parameter" variability="tunable" initial="exact" description="Feedback gain c (g1 = c J~)">
      <Real start="10.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="law.epsilon" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Dither period epsilon (dither frequency 2 pi kappa / epsilon)">
      <Real unit="s" start="0.2992"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="law.omega" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Constant turn rate Omega of the unicycle">
      <Real unit="rad/s" start="1.4"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="law.kappa" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Integer frequency multiplier kappa (&gt;= 1)">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="law.delay_compensation" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Delay compensation: the feedback harmonic is evaluated at t - tau_c (0: none)">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="filter.enabled" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="High-pass filter J~ = J - e h, dh/dt = J - e h">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="filter.e" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="High-pass filter constant e">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="filter.h0" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Initial filter state h(0)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="robot.v_max" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Speed limit (0: none)">
      <Real unit="m/s" start="0.22"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="robot.omega_max" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Turn-rate limit (0: none)">
      <Real unit="rad/s" start="2.84"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="robot.v_quantum" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Speed commands truncated to multiples of this (0: off)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="robot.omega_quantum" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Turn-rate commands truncated to multiples of this (0: off)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="control.quantisation" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="How sampled commands meet the robot's quanta">
      <Enumeration declaredType="Quantisation" start="1"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="J" valueReference="16" causality="input" variability="continuous" description="Measured objective, sampled at each communication point">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="v" valueReference="17" causality="output" variability="discrete" initial="calculated" description="Speed command for J at this communication point">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="omega" valueReference="18" causality="output" variability="discrete" initial="calculated" description="Turn-rate command">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="h" valueReference="19" causality="output" variability="discrete" initial="calculated" description="State of the high-pass filter at this communication point">
      <Real/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="law.speed_amplitude" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="bounded: speed amplitude A (|v| &lt;= A)">
      <Real unit="m/s" start="1.0"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="law.phase_gain" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="bounded: phase gain kappa, rad per normalised change of J (0: 0.3 omega)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="law.gradient_time" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="bounded: time constant T_g of the running mean G of |dJ/dt|">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="law.gradient_floor" valueReference="23" causality="parameter" variability="fixed" initial="exact" description="bounded: floor G_min of G, J/s (0: none)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="law.increment_clip" valueReference="24" causality="parameter" variability="fixed" initial="exact" description="bounded: each change of J clipped to +-(this G dt) before it enters G and phi (0: none)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="law.order_item" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Item number of law.order (1 = first, 2 = third, 3 = bounded) for masters that ignore Enumeration variables; 0: law.order decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="control.quantisation_item" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="Item number of control.quantisation (1 = truncate, 2 = error-feedback) for masters that ignore Enumeration variables; 0: control.quantisation decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="control.rate_hz" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Control rate of the sampled mode">
      <Real unit="Hz" start="100.0"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="law.rest" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Come to rest at the source and restart when it moves (sampled mode)">
      <Enumeration declaredType="RestMode" start="1"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="law.rest_window" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="rest: averaging time of the gradient test and of the rest baseline">
      <Real unit="s" start="2.0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="law.rest_decay" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="rest: time constant of the speed's decay to rest">
      <Real unit="s" start="2.0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="x" valueReference="32" causality="input" variability="continuous" description="Robot x where J was read (only the source estimate uses it)">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="y" valueReference="33" causality="input" variability="continuous" description="Robot y where J was read">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="source_x" valueReference="34" causality="output" variability="discrete" initial="calculated" description="Estimated source x (while settling or at rest; 0 while source_known is false)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="source_y" valueReference="35" causality="output" variability="discrete" initial="calculated" description="Estimated source y (0 while source_known is false)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="source_radius" valueReference="36" causality="output" variability="discrete" initial="calculated" description="Radius around (source_x, source_y) that holds the source with 99 % confidence (0 while source_known is false)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="at_rest" valueReference="37" causality="output" variability="discrete" initial="calculated" description="The controller is at rest at the source, sending zero velocity (law.rest = auto)">
      <Boolean/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="source_known" valueReference="38" causality="output" variability="discrete" initial="calculated" description="source_x, source_y and source_radius hold an estimate">
      <Boolean/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="lost" valueReference="39" causality="output" variability="discrete" initial="calculated" description="The readings keep rising while the law seeks: the source gets away faster than it follows">
      <Boolean/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="law.rest_item" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="Item number of law.rest (1 = off, 2 = auto) for masters that ignore Enumeration variables; 0: law.rest decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="law.rest_resolution" valueReference="41" causality="parameter" variability="fixed" initial="exact" description="rest: settle once the gradient is this share of the steepest met (0: at the noise floor)">
      <Real start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="18" dependencies="17"/>
      <Unknown index="19" dependencies="17"/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="34" dependencies="17 32 33"/>
      <Unknown index="35" dependencies="17 32 33"/>
      <Unknown index="36" dependencies="17 32 33"/>
      <Unknown index="37" dependencies="17 32 33"/>
      <Unknown index="38" dependencies="17 32 33"/>
      <Unknown index="39" dependencies="17 32 33"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
