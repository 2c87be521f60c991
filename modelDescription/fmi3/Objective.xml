<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Objective" instantiationToken="{ea0c5ed5-f1c0-ea94-3ef2-eb2c40e36d0f}" description="Objective field J(x, y) for source seeking: quartic, quadratic, even power or light" generationTool="esc-fmu" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="Objective" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="true" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" providesIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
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
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calls that change the instance's state"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning or fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.02"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time" unit="s"/>
    <Enumeration name="objective.kind" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Objective field J(x, y)" declaredType="ObjectiveKind" start="1"/>
    <Float64 name="objective.c1" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Coefficient C1 of the x term" start="1.0"/>
    <Float64 name="objective.c2" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Coefficient C2 of the y term" start="1.0"/>
    <Float64 name="objective.xd" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="x of the minimiser (the lamp for light)" unit="m" start="1.0"/>
    <Float64 name="objective.yd" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="y of the minimiser (the lamp for light)" unit="m" start="-2.0"/>
    <Int32 name="objective.power" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Even power m of kind = power (2, 4, 6 or 8)" start="4"/>
    <Float64 name="objective.offset" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Constant added to J (a sensor's constant reading)" start="0.0"/>
    <Float64 name="objective.ambient" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="light: the reading far from the lamp" start="3000.0"/>
    <Float64 name="objective.peak" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="light: how far the reading falls at the lamp" start="2000.0"/>
    <Float64 name="objective.width" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="light: radius scale sigma of the lit spot" unit="m" start="0.5"/>
    <Enumeration name="objective.profile" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="light: local shape of the peak" declaredType="LightProfile" start="1"/>
    <Float64 name="x" valueReference="12" causality="input" variability="continuous" description="Position x" unit="m" start="1.6"/>
    <Float64 name="y" valueReference="13" causality="input" variability="continuous" description="Position y" unit="m" start="-1.4"/>
    <Float64 name="J" valueReference="14" causality="output" variability="continuous" initial="calculated" description="Objective J(x, y)"/>
    <Int32 name="objective.kind_item" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.kind (1 = quartic, 2 = quadratic, 3 = power, 4 = light, 5 = lamp) for masters that ignore Enumeration variables; 0: objective.kind decides" start="0"/>
    <Int32 name="objective.profile_item" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Item number of objective.profile (1 = flat-top, 2 = gaussian) for masters that ignore Enumeration variables; 0: objective.profile decides" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="14" dependencies="12 13"/>
    <InitialUnknown valueReference="14"/>
  </ModelStructure>
</fmiModelDescription>
