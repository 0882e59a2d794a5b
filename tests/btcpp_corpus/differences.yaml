# The corpus trees where pegbt and BehaviorTree.CPP 4.10 differ on purpose (docs/guide/btcpp.md,
# "Deliberate differences"): tests/trees/test_btcpp_golden.py checks that each of them still
# differs from BT.CPP's golden outcome in just the way `found` records (btcpp_reference.differences'
# own lines), and that every other corpus tree matches it. `why`: the reason, as the guide gives it.
retry_forever_instant:
  why: 'retry -1 of a child that finishes in its first tick: pegbt starts one attempt per tick, BT.CPP
    loops within the tick (a forever loop of an instant child would never end the tick)'
  found:
  - 'end time: pegbt 0.024 s, BT.CPP 0 s'
  - 'stages: pegbt only [''/retry_forever_instant SUCCESS 0.000000-0.024000'', ''/retry_forever_instant/sequence
    SUCCESS 0.000000-0.024000'', ''/retry_forever_instant/sequence/Script SUCCESS 0.000000-0.024000'',
    ''/retry_forever_instant/sequence/ScriptCondition FAILURE 0.000000-0.016000'', ''/retry_forever_instant/sequence/ScriptCondition
    SUCCESS 0.024000-0.024000'']; BT.CPP only [''/retry_forever_instant SUCCESS 0.000000-0.000000'', ''/retry_forever_instant/sequence
    SUCCESS 0.000000-0.000000'', ''/retry_forever_instant/sequence/Script SUCCESS 0.000000-0.000000'',
    ''/retry_forever_instant/sequence/ScriptCondition FAILURE 0.000000-0.000000'', ''/retry_forever_instant/sequence/ScriptCondition
    SUCCESS 0.000000-0.000000'']'
repeat_forever_instant:
  why: 'repeat -1 of a child that finishes in its first tick: pegbt starts one cycle per tick, BT.CPP
    loops within the tick'
  found:
  - 'end time: pegbt 0.024 s, BT.CPP 0 s'
  - 'stages: pegbt only [''/repeat_forever_instant FAILURE 0.000000-0.024000'', ''/repeat_forever_instant/sequence
    FAILURE 0.000000-0.024000'', ''/repeat_forever_instant/sequence/Script SUCCESS 0.000000-0.024000'',
    ''/repeat_forever_instant/sequence/ScriptCondition SUCCESS 0.000000-0.016000'', ''/repeat_forever_instant/sequence/ScriptCondition
    FAILURE 0.024000-0.024000'']; BT.CPP only [''/repeat_forever_instant FAILURE 0.000000-0.000000'',
    ''/repeat_forever_instant/sequence FAILURE 0.000000-0.000000'', ''/repeat_forever_instant/sequence/Script
    SUCCESS 0.000000-0.000000'', ''/repeat_forever_instant/sequence/ScriptCondition SUCCESS 0.000000-0.000000'',
    ''/repeat_forever_instant/sequence/ScriptCondition FAILURE 0.000000-0.000000'']'
script_runtime_error:
  why: 'a Script''s run-time error: pegbt''s leaf fails with the message as its reason, so a fallback
    can recover; BT.CPP''s Script throws out of the tick'
  found:
  - 'BT.CPP''s tick threw: Exception in node ''Script::2'' [Script]: Error in script [s := ''peg''; s
    = s - 1]

    Operation not permitted'
  - 'root status: pegbt SUCCESS, BT.CPP ERROR'
  - 'stages: pegbt only [''/script_runtime_error SUCCESS 0.000000-0.000000'', ''/script_runtime_error/Script
    FAILURE 0.000000-0.000000'', ''/script_runtime_error/Succeed SUCCESS 0.000000-0.000000'']; BT.CPP
    only none'
script_typed_entry:
  why: a BT.CPP entry keeps the type of its first value (an integer refuses 0.5 and the Script throws);
    pegbt lets any value replace any other
  found:
  - 'BT.CPP''s tick threw: Exception in node ''Script::2'' [Script]: Invalid floating point to integer
    conversion'
  - 'root status: pegbt SUCCESS, BT.CPP ERROR'
  - 'stages: pegbt only [''/script_typed_entry SUCCESS 0.000000-0.000000'', ''/script_typed_entry/Script
    SUCCESS 0.000000-0.000000'', ''/script_typed_entry/ScriptCondition SUCCESS 0.000000-0.000000'']; BT.CPP
    only none'
