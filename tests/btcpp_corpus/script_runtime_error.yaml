pegbt: 1
name: script_runtime_error
doc: "A script that fails at run time: pegbt's Script fails, BT.CPP's throws and the tick aborts."
root:
  fallback:
    - skill: Script
      with: {code: "s := 'peg'; s = s - 1"}
    - skill: Succeed
