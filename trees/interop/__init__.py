"""Other tools' formats and protocols, checked against BehaviorTree.CPP 4.10 itself: its XML, its
reference runs, Groot2 monitoring and FileLogger2 logs."""
