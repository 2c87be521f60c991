<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Objective" guid="{9e17ef2b-0561-2d74-d1e1-ea53f7206dfb}" description="Objective field J(x, y) for source seeking: quartic, quadratic, even power or light" generationTool="esc-fmu" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Objective" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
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
  </TypeDefinitions>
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
    <ScalarVariable name="objective.kind" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Objective field J(x, y)">
      <Enumeration declaredType="ObjectiveKind" start="1"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="objective.c1" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Coefficient C1 of the x term">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="objective.c2" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Coefficient C2 of the y term">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="objective.xd" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="x of the minimiser (the lamp for light)">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="objective.yd" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="y of the minimiser (the lamp for light)">
      <Real unit="m" start="-2.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="objective.power" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Even power m of kind = power (2, 4, 6 or 8)">
      <Integer start="4"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="objective.offset" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Constant added to J (a sensor's constant reading)">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="objective.ambient" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="light: the reading far from the lamp">
      <Real start="3000.0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="objective.peak" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="light: how far the reading falls at the lamp">
      <Real start="2000.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="objective.width" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="light: radius scale sigma of the lit spot">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="objective.profile" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="light: local shape of the peak">
      <Enumeration declaredType="LightProfile" start="1"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="x" valueReference="12" causality="input" variability="continuous" description="Position x">
      <Real unit="m" start="1.6"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="y" valueReference="13" causality="input" variability="continuous" description="Position y">
      <Real unit="m" start="-1.4"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="J" valueReference="14" causality="output" variability="continuous" initial="calculated" description="Objective J(x, y)">
      <Real/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="objective.kind_item" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.kind (1 = quartic, 2 = quadratic, 3 = power, 4 = light, 5 = lamp) for masters that ignore Enumeration variables; 0: objective.kind decides">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="objective.profile_item" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.profile (1 = flat-top, 2 = gaussian) for masters that ignore Enumeration variables; 0: objective.profile decides">
      <Integer start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="15" dependencies="13 14"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="15"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
