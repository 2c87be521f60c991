<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="EscUnicycle" guid="{ffcdf660-c739-166e-f7c6-f8961176d2cb}" description="Extremum-seeking source seeking by a unicycle: the closed loop of a scenario" generationTool="esc-fmu" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="EscUnicycle" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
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
    <SimpleType name="ObjectiveKind">
      <Enumeration>
        <Item name="quartic" value="1" description="C1 (x-xd)^4 + C2 (y-yd)^4"/>
        <Item name="quadratic" value="2" description="C1 (x-xd)^2 + C2 (y-yd)^2"/>
        <Item name="power" value="3" description="C1 (x-xd)^m + C2 (y-yd)^m, m = objective.power"/>
        <Item name="light" value="4" description="ambient - peak exp(-shape(r^2/(2 width^2)))"/>
        <Item name="lamp" value="5" description="a lamp at lamp_height read by a photoresistor divider into an adc_bits ADC"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="LightProfile">
      <Enumeration>
        <Item name="flat-top" value="1" description="quartic near the lamp: the third-order law converges"/>
        <Item name="gaussian" value="2" description="quadratic near the lamp: use the first-order law"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ControlMode">
      <Enumeration>
        <Item name="continuous" value="1" description="the law evaluated inside the integrator"/>
        <Item name="sampled" value="2" description="the law evaluated at control.rate_hz, commands held"/>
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
    <SimpleType name="Motion">
      <Enumeration>
        <Item name="none" value="1" description="the source stays where it is"/>
        <Item name="step" value="2" description="the source jumps by (motion_dx, motion_dy) at motion_start"/>
        <Item name="ramp" value="3" description="the source moves at (motion_vx, motion_vy) from motion_start to motion_end"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calls that change the instance's state"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning or fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="100.0" stepSize="0.01"/>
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
      <Real start="0.5"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="law.c" valueReference="3" causality="parameter" variability="tunable" initial="exact" description="Feedback gain c (g1 = c J~)">
      <Real start="0.5"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="law.epsilon" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Dither period epsilon (dither frequency 2 pi kappa / epsilon)">
      <Real unit="s" start="0.001"/>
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
      <Boolean start="false"/>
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
    <ScalarVariable name="objective.kind" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Objective field J(x, y)">
      <Enumeration declaredType="ObjectiveKind" start="1"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="objective.c1" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Coefficient C1 of the x term">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="objective.c2" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Coefficient C2 of the y term">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="objective.xd" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="x of the minimiser (the lamp for light)">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="objective.yd" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="y of the minimiser (the lamp for light)">
      <Real unit="m" start="-2.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="objective.power" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Even power m of kind = power (2, 4, 6 or 8)">
      <Integer start="4"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="objective.offset" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Constant added to J (a sensor's constant reading)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="objective.ambient" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="light: the reading far from the lamp">
      <Real start="3000.0"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="objective.peak" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="light: how far the reading falls at the lamp">
      <Real start="2000.0"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="objective.width" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="light: radius scale sigma of the lit spot">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="objective.profile" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="light: local shape of the peak">
      <Enumeration declaredType="LightProfile" start="1"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="measurement.noise_variance" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="Variance of the zero-mean Gaussian noise on J">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="measurement.noise_sample_time" valueReference="23" causality="parameter" variability="fixed" initial="exact" description="Each noise draw is held this long (0: a new draw every sample, sampled mode)">
      <Real unit="s" start="0.01"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="measurement.seed" valueReference="24" causality="parameter" variability="fixed" initial="exact" description="Seed of the noise (&gt;= 0)">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="measurement.delay" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Transport delay on J (J(0) is seen before it)">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="measurement.quantum" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="J is rounded to a multiple of this (0: off)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="robot.x0" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Initial x">
      <Real unit="m" start="1.6"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="robot.y0" valueReference="28" causality="parameter" variability="fixed" initial="exact" description="Initial y">
      <Real unit="m" start="-1.4"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="robot.theta0" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Initial heading">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="robot.v_max" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="Speed limit (0: none)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="robot.omega_max" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="Turn-rate limit (0: none)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="robot.v_quantum" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="Speed commands truncated to multiples of this (0: off)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="robot.omega_quantum" valueReference="33" causality="parameter" variability="fixed" initial="exact" description="Turn-rate commands truncated to multiples of this (0: off)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="control.mode" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="How the law reaches the robot">
      <Enumeration declaredType="ControlMode" start="1"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="control.rate_hz" valueReference="35" causality="parameter" variability="fixed" initial="exact" description="Control rate of the sampled mode">
      <Real unit="Hz" start="50.0"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="control.quantisation" valueReference="36" causality="parameter" variability="fixed" initial="exact" description="How sampled commands meet the robot's quanta">
      <Enumeration declaredType="Quantisation" start="1"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="sim.step" valueReference="37" causality="parameter" variability="fixed" initial="exact" description="Internal step (0: epsilon/100 continuous, a tenth of the control period sampled)">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="sim.divergence_distance" valueReference="38" causality="parameter" variability="fixed" initial="exact" description="A run farther than this from the target stops as diverged">
      <Real unit="m" start="100.0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="sim.divergence_factor" valueReference="39" causality="parameter" variability="fixed" initial="exact" description="... or farther than this many times the initial distance (never less than 0.5 m)">
      <Real start="2.0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="use_external_objective" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="Take the measurement from the input J_external instead of the objective parameters">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="J_external" valueReference="41" causality="input" variability="continuous" description="Measured objective supplied by the importer (used when use_external_objective)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="x" valueReference="42" causality="output" variability="continuous" initial="calculated" description="Robot x">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="y" valueReference="43" causality="output" variability="continuous" initial="calculated" description="Robot y">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="theta" valueReference="44" causality="output" variability="continuous" initial="calculated" description="Robot heading">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="v" valueReference="45" causality="output" variability="continuous" initial="calculated" description="Speed applied to the robot">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="omega" valueReference="46" causality="output" variability="continuous" initial="calculated" description="Turn rate applied to the robot">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="J" valueReference="47" causality="output" variability="continuous" initial="calculated" description="Objective at (x, y) (J_external with an external objective)">
      <Real/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="J_measured" valueReference="48" causality="output" variability="continuous" initial="calculated" description="What the controller sees: delayed, noisy, quantised J">
      <Real/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="h" valueReference="49" causality="output" variability="continuous" initial="calculated" description="State of the high-pass filter">
      <Real/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="distance" valueReference="50" causality="output" variability="continuous" initial="calculated" description="Distance to the target (objective.xd, objective.yd)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="law.speed_amplitude" valueReference="51" causality="parameter" variability="fixed" initial="exact" description="bounded: speed amplitude A (|v| &lt;= A)">
      <Real unit="m/s" start="1.0"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="law.phase_gain" valueReference="52" causality="parameter" variability="fixed" initial="exact" description="bounded: phase gain kappa, rad per normalised change of J (0: 0.3 omega)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="law.gradient_time" valueReference="53" causality="parameter" variability="fixed" initial="exact" description="bounded: time constant T_g of the running mean G of |dJ/dt|">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="law.gradient_floor" valueReference="54" causality="parameter" variability="fixed" initial="exact" description="bounded: floor G_min of G, J/s (0: none)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="measurement.sample_rate_hz" valueReference="55" causality="parameter" variability="fixed" initial="exact" description="The sensor's own rate (0: J seen continuously); each sample is held">
      <Real unit="Hz" start="0.0"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="measurement.delay_jitter" valueReference="56" causality="parameter" variability="fixed" initial="exact" description="With sample_rate_hz: each sample is delay + U(0, delay_jitter) old">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="law.increment_clip" valueReference="57" causality="parameter" variability="fixed" initial="exact" description="bounded: each change of J clipped to +-(this G dt) before it enters G and phi (0: none)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="law.order_item" valueReference="58" causality="parameter" variability="fixed" initial="exact" description="Item number of law.order (1 = first, 2 = third, 3 = bounded) for masters that ignore Enumeration variables; 0: law.order decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="objective.kind_item" valueReference="59" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.kind (1 = quartic, 2 = quadratic, 3 = power, 4 = light, 5 = lamp) for masters that ignore Enumeration variables; 0: objective.kind decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="objective.profile_item" valueReference="60" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.profile (1 = flat-top, 2 = gaussian) for masters that ignore Enumeration variables; 0: objective.profile decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="control.mode_item" valueReference="61" causality="parameter" variability="fixed" initial="exact" description="Item number of control.mode (1 = continuous, 2 = sampled) for masters that ignore Enumeration variables; 0: control.mode decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="control.quantisation_item" valueReference="62" causality="parameter" variability="fixed" initial="exact" description="Item number of control.quantisation (1 = truncate, 2 = error-feedback) for masters that ignore Enumeration variables; 0: control.quantisation decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="arrival_distance" valueReference="63" causality="parameter" variability="fixed" initial="exact" description="End the run at the first integration step (external objective: control period) within this distance of the target: FMI 3.0 returns early with terminateSimulation, FMI 2.0 gives fmi2Discard with fmi2Terminated; 0: never">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="law.rest" valueReference="64" causality="parameter" variability="fixed" initial="exact" description="Come to rest at the source and restart when it moves (sampled mode)">
      <Enumeration declaredType="RestMode" start="1"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="law.rest_window" valueReference="65" causality="parameter" variability="fixed" initial="exact" description="rest: averaging time of the gradient test and of the rest baseline">
      <Real unit="s" start="2.0"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="law.rest_decay" valueReference="66" causality="parameter" variability="fixed" initial="exact" description="rest: time constant of the speed's decay to rest">
      <Real unit="s" start="2.0"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="objective.lamp_height" valueReference="67" causality="parameter" variability="fixed" initial="exact" description="lamp: height h of the lamp above the sensor">
      <Real unit="m" start="0.33"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="objective.lambertian_order" valueReference="68" causality="parameter" variability="fixed" initial="exact" description="lamp: Lambertian order m of the lamp (0: isotropic)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="objective.photo_gamma" valueReference="69" causality="parameter" variability="fixed" initial="exact" description="lamp: photoresistor exponent gamma, R ~ E^-gamma">
      <Real start="0.7"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="objective.divider_ratio" valueReference="70" causality="parameter" variability="fixed" initial="exact" description="lamp: divider resistor over the photoresistor's resistance below the lamp">
      <Real start="3.095"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="objective.adc_bits" valueReference="71" causality="parameter" variability="fixed" initial="exact" description="lamp: ADC resolution in bits (1 to 24)">
      <Integer start="12"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="objective.motion" valueReference="72" causality="parameter" variability="fixed" initial="exact" description="How the minimiser moves during the run (sampled mode)">
      <Enumeration declaredType="Motion" start="1"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="objective.motion_start" valueReference="73" causality="parameter" variability="fixed" initial="exact" description="motion: when it starts (the step's time)">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="objective.motion_end" valueReference="74" causality="parameter" variability="fixed" initial="exact" description="ramp: when it stops">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="objective.motion_dx" valueReference="75" causality="parameter" variability="fixed" initial="exact" description="step: the jump along x">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="objective.motion_dy" valueReference="76" causality="parameter" variability="fixed" initial="exact" description="step: the jump along y">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="objective.motion_vx" valueReference="77" causality="parameter" variability="fixed" initial="exact" description="ramp: the velocity along x">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="objective.motion_vy" valueReference="78" causality="parameter" variability="fixed" initial="exact" description="ramp: the velocity along y">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="measurement.lag" valueReference="79" causality="parameter" variability="fixed" initial="exact" description="The sensor's first-order lag, time constant (0: none; sampled mode)">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="source_x" valueReference="81" causality="output" variability="discrete" initial="calculated" description="Estimated source x (while settling or at rest; 0 while source_known is false)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="source_y" valueReference="82" causality="output" variability="discrete" initial="calculated" description="Estimated source y (0 while source_known is false)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="source_radius" valueReference="83" causality="output" variability="discrete" initial="calculated" description="Radius around (source_x, source_y) that holds the source with 99 % confidence (0 while source_known is false)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="at_rest" valueReference="84" causality="output" variability="discrete" initial="calculated" description="The controller is at rest at the source, sending zero velocity (law.rest = auto)">
      <Boolean/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="source_known" valueReference="85" causality="output" variability="discrete" initial="calculated" description="source_x, source_y and source_radius hold an estimate">
      <Boolean/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="lost" valueReference="86" causality="output" variability="discrete" initial="calculated" description="The readings keep rising while the law seeks: the source gets away faster than it follows">
      <Boolean/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="law.rest_item" valueReference="87" causality="parameter" variability="fixed" initial="exact" description="Item number of law.rest (1 = off, 2 = auto) for masters that ignore Enumeration variables; 0: law.rest decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="objective.motion_item" valueReference="88" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.motion (1 = none, 2 = step, 3 = ramp) for masters that ignore Enumeration variables; 0: objective.motion decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="law.rest_resolution" valueReference="89" causality="parameter" variability="fixed" initial="exact" description="rest: settle once the gradient is this share of the steepest met (0: at the noise floor)">
      <Real start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
