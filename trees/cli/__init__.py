"""The `pegbt` command line and what only it prints."""
