"""004's contact-state classifier: windows from the inclined_lock cell (`data`), training and
Table 2 metrics (`train`), and `pegbt train contact-state` (`command`, a `pegbt.commands`
plug-in). The model itself, what the leaves load, is `pegbt.skills.contact_state`."""
