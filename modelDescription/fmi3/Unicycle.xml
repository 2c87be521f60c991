<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Unicycle" instantiationToken="{39e76b6c-5211-3aa0-1906-e0ecb3060097}" description="Unicycle kinematics with speed limits and command quantisation, exact arcs" generationTool="esc-fmu" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="Unicycle" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="true" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calls that change the instance's state"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning or fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.02"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time" unit="s"/>
    <Float64 name="robot.x0" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Initial x" unit="m" start="1.6"/>
    <Float64 name="robot.y0" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Initial y" unit="m" start="-1.4"/>
    <Float64 name="robot.theta0" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Initial heading" unit="rad" start="0.0"/>
    <Float64 name="robot.v_max" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Speed limit (0: none)" unit="m/s" start="0.0"/>
    <Float64 name="robot.omega_max" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Turn-rate limit (0: none)" unit="rad/s" start="0.0"/>
    <Float64 name="robot.v_quantum" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Speed commands truncated to multiples of this (0: off)" unit="m/s" start="0.0"/>
    <Float64 name="robot.omega_quantum" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Turn-rate commands truncated to multiples of this (0: off)" unit="rad/s" start="0.0"/>
    <Float64 name="v" valueReference="8" causality="input" variability="continuous" description="Speed command, held over the communication step" unit="m/s" start="0.0"/>
    <Float64 name="omega" valueReference="9" causality="input" variability="continuous" description="Turn-rate command, held over the step" unit="rad/s" start="0.0"/>
    <Float64 name="x" valueReference="10" causality="output" variability="continuous" initial="calculated" description="Robot x" unit="m"/>
    <Float64 name="y" valueReference="11" causality="output" variability="continuous" initial="calculated" description="Robot y" unit="m"/>
    <Float64 name="theta" valueReference="12" causality="output" variability="continuous" initial="calculated" description="Robot heading" unit="rad"/>
    <Float64 name="pose" valueReference="13" causality="output" variability="continuous" initial="calculated" description="Robot pose [x, y, theta] (m, m, rad): the scalar outputs x, y, theta as one array">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
  </ModelStructure>
</fmiModelDescription>
