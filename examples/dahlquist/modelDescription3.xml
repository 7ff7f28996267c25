<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="dahlquist" instantiationToken="{3c9e5b1a-7d42-4f0e-9a6b-2e8d1c5f0b73}" description="Dahlquist's test equation dx/dt = -k x (an example FMU of fmi2-export and fmi3-export)" author="fescycle project" version="0.1.0" generationTool="fmi3-export (fescycle)" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="dahlquist" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages of the model"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.005"/>
  <ModelVariables>
    <Float64 name="time" valueReference="3" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="k" valueReference="0" causality="parameter" variability="fixed" description="Decay rate k of dx/dt = -k x" start="1" unit="1/s" min="0" max="1000000"/>
    <Float64 name="u" valueReference="2" causality="input" variability="continuous" description="Forcing u of dx/dt = -k x + u, held over each step" start="0"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="exact" description="The state x, x(0) its start value (settable before initialisation)" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
  </ModelStructure>
</fmiModelDescription>
