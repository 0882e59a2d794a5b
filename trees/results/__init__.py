"""What runs produced, for people and programs: episode and batch results, the results file and its
schemas, summaries, reports and plots."""
