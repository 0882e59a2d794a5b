pegbt: 1
name: retry_timeout
doc: "Each retry attempt gets its own timeout (timeout inside retry)."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0"}
    - sequence:
        - skill: Script
          with: {code: "n += 1"}
        - skill: Wait
          with: {duration: "0.3 s"}
          timeout: "0.1 s"
      retry: 3
