pegbt: 1
name: decorator_order
doc: "Decorators nest innermost first: timeout inside retry inside invert."
root:
  skill: Wait
  with: {duration: "1 s"}
  timeout: "0.1 s"
  retry: 2
  invert: true
