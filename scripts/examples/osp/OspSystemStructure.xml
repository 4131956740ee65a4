<?xml version="1.0" encoding="utf-8"?>
<!-- TubePump and Windkessel for libcosim, written by scripts/examples/coupled_system.py from its description of the system: edit that, not this. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>0.01</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="pump" source="../../../build/TubePump.fmu">
      <InitialValues>
        <InitialValue variable="scene"><String value="fast_loop"/></InitialValue>
        <InitialValue variable="threads"><Integer value="1"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="windkessel" source="../../../build/Windkessel.fmu">
      <InitialValues>
        <InitialValue variable="C"><Real value="0.05"/></InitialValue>
        <InitialValue variable="R"><Real value="10.0"/></InitialValue>
      </InitialValues>
    </Simulator>
  </Simulators>
  <Connections>
    <VariableConnection>
      <Variable simulator="pump" name="step_loop_flow"/>
      <Variable simulator="windkessel" name="flow"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="windkessel" name="pressure_head"/>
      <Variable simulator="pump" name="pressure_head"/>
    </VariableConnection>
  </Connections>
</OspSystemStructure>
