pegbt: 1
name: include_decorated
doc: "Modifiers on an include wrap the SubTree."
root:
  fallback:
    - include: parts/pause.yaml
      with: {pause: "1 s"}
      timeout: "0.2 s"
    - include: parts/count.yaml
      retry: 2
