# A batch that fails at a named node: a fallback whose first child times out and whose second
# fails with a reason; the last node never starts. tests/trees/test_tree_svg.py, test_report_browser.py
pegbt: 1
name: give_up_demo
root:
  sequence:
    - skill: Wait
      with: {duration: "0.1 s"}
      name: first
    - fallback:
        - skill: Wait
          with: {duration: "2 s"}
          timeout: "0.2 s"
          name: slow
        - skill: Fail
          with: {reason: "gave up after the timeout"}
          name: give_up
      name: wait_or_give_up
    - skill: Wait
      with: {duration: "1 s"}
      name: never
