<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Unicycle" guid="{72a322ea-498c-b5b1-7286-296325134426}" description="Unicycle kinematics with speed limits and command quantisation, exact arcs" generationTool="esc-fmu" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Unicycle" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false" providesDirectionalDerivative="false"/>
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
    <!-- 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="robot.x0" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Initial x">
      <Real unit="m" start="1.6"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="robot.y0" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Initial y">
      <Real unit="m" start="-1.4"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="robot.theta0" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Initial heading">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="robot.v_max" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Speed limit (0: none)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="robot.omega_max" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Turn-rate limit (0: none)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="robot.v_quantum" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Speed commands truncated to multiples of this (0: off)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="robot.omega_quantum" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Turn-rate commands truncated to multiples of this (0: off)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="v" valueReference="8" causality="input" variability="continuous" description="Speed command, held over the communication step">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="omega" valueReference="9" causality="input" variability="continuous" description="Turn-rate command, held over the step">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="x" valueReference="10" causality="output" variability="continuous" initial="calculated" description="Robot x">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="y" valueReference="11" causality="output" variability="continuous" initial="calculated" description="Robot y">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="theta" valueReference="12" causality="output" variability="continuous" initial="calculated" description="Robot heading">
      <Real unit="rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
