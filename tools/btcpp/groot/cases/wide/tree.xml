<?xml version='1.0' encoding='UTF-8'?>
<root BTCPP_format="4" main_tree_to_execute="groot_wide">
  <BehaviorTree ID="groot_wide">
    <Sequence name="groot_wide">
      <ReactiveSequence name="reactive_sequence">
        <CheckBlackboard name="CheckBlackboard" key="mode" equals="a" mode="{mode}" />
        <Wait name="Wait" duration="0.016" />
      </ReactiveSequence>
      <ReactiveFallback name="reactive_fallback">
        <Fail name="Fail" />
        <Script name="Script" code="ready = true" />
      </ReactiveFallback>
      <Parallel name="parallel" success_count="1" failure_count="-1">
        <Script name="Script" code="attempts += 1" />
        <Wait name="Wait" duration="0.04" />
      </Parallel>
      <IfThenElse name="if_then_else">
        <ScriptCondition name="ScriptCondition" code="attempts &lt; 3" />
        <Script name="Script" code="travel += 0.0005" />
        <Fail name="Fail" />
      </IfThenElse>
      <WhileDoElse name="while_do_else">
        <ScriptCondition name="ScriptCondition" code="attempts &lt; 1" />
        <Fail name="Fail" />
        <Script name="Script" code="attempts += 1" />
      </WhileDoElse>
      <Switch2 name="switch" variable="{mode}" case_1="a" case_2="b">
        <Wait name="Wait" duration="0.008" />
        <Fail name="Fail" />
        <Fail name="Fail#2" />
      </Switch2>
      <RunOnce>
        <Delay delay_msec="16">
          <ForceSuccess>
            <Inverter>
              <Repeat num_cycles="2">
                <RetryUntilSuccessful num_attempts="2">
                  <Timeout msec="1000">
                    <Wait name="Wait" duration="0.024" />
                  </Timeout>
                </RetryUntilSuccessful>
              </Repeat>
            </Inverter>
          </ForceSuccess>
        </Delay>
      </RunOnce>
      <IfThenElse>
        <CheckBlackboard name="Script@success_if" key="mode" equals="z" mode="{mode}" />
        <AlwaysSuccess />
        <ReactiveSequence _skipIf="attempts &gt; 9">
          <CheckBlackboard name="Script@guard" key="mode" equals="a" mode="{mode}" />
          <Script name="Script" code="attempts += 1" />
        </ReactiveSequence>
      </IfThenElse>
      <Timeout msec="2000">
        <SubTree ID="part_678081" name="part" done="{finished}" />
      </Timeout>
      <SubTree ID="part_3c049b" name="shared_part" _autoremap="true" />
      <SubTree ID="part_678081" name="own_part" />
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="part_678081">
    <Sequence>
      <Wait name="Wait" duration="0.1" />
      <SetBlackboard name="SetBlackboard" value="true" output_key="done" />
      <CheckBlackboard name="CheckBlackboard" key="done" equals="true" done="{done}" />
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="part_3c049b">
    <Sequence>
      <Wait name="Wait" duration="0.05" />
      <SetBlackboard name="SetBlackboard" value="true" output_key="done" />
      <CheckBlackboard name="CheckBlackboard" key="done" equals="true" done="{done}" />
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="CheckBlackboard">
      <input_port name="key" type="std::string">blackboard key to read</input_port>
      <input_port name="equals" type="BT::AnyTypeAllowed">the value the key must hold</input_port>
      <input_port name="done" type="BT::AnyTypeAllowed">blackboard entry</input_port>
      <input_port name="mode" type="BT::AnyTypeAllowed">blackboard entry</input_port>
    </Condition>
    <Action ID="Fail">
      <input_port name="reason" type="std::string" default="Fail leaf reached">reason reported for the failure</input_port>
    </Action>
    <Action ID="Wait">
      <input_port name="duration" type="double">how long to wait [s]</input_port>
    </Action>
  </TreeNodesModel>
</root>