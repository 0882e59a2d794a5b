# The corpus trees where pegbt and BehaviorTree.CPP 4.10 differ on purpose (docs/guide/btcpp.md,
# "Deliberate differences"): tests/trees/test_btcpp_golden.py checks that each of them still
# differs from BT.CPP's golden outcome and that every other corpus tree matches it.
retry_forever_instant: >-
  retry -1 of a child that finishes in its first tick: pegbt starts one attempt per tick, BT.CPP
  loops within the tick (a forever loop of an instant child would never end the tick)
repeat_forever_instant: >-
  repeat -1 of a child that finishes in its first tick: pegbt starts one cycle per tick, BT.CPP
  loops within the tick
script_runtime_error: >-
  a Script's run-time error: pegbt's leaf fails with the message as its reason, so a fallback can
  recover; BT.CPP's Script throws out of the tick
script_typed_entry: >-
  a BT.CPP entry keeps the type of its first value (an integer refuses 0.5 and the Script throws);
  pegbt lets any value replace any other
