<?xml version='1.0' encoding='UTF-8'?>
<root BTCPP_format="4" main_tree_to_execute="logic_demo">
  <BehaviorTree ID="logic_demo">
    <Sequence name="logic_demo">
      <Wait name="Wait" duration="0.5" />
      <Fallback name="wait_or_recover">
        <Timeout msec="1000">
          <Wait name="Wait" duration="2.0" />
        </Timeout>
        <SubTree ID="recover" name="recover" done="{done}" />
      </Fallback>
      <CheckBlackboard name="CheckBlackboard" key="done" equals="true" done="{done}" />
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="recover">
    <Sequence>
      <Wait name="Wait" duration="0.2" />
      <SetBlackboard name="SetBlackboard" value="true" output_key="done" />
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="CheckBlackboard">
      <input_port name="key" type="std::string">blackboard key to read</input_port>
      <input_port name="equals" type="BT::AnyTypeAllowed">the value the key must hold</input_port>
      <input_port name="done" type="BT::AnyTypeAllowed">blackboard entry</input_port>
    </Condition>
    <Action ID="Wait">
      <input_port name="duration" type="double">how long to wait [s]</input_port>
    </Action>
  </TreeNodesModel>
</root>