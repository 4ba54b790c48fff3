# Tests of planner.
