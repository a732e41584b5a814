# Tests of agents/.
