pegbt: 1
name: timeout_expiry_tick
doc: "A child that would finish in the very tick its timeout expires: the timeout fails it without ticking it."
root:
  skill: Wait
  with: {duration: "0.496 s"}
  timeout: "0.496 s"
