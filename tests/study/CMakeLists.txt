# Tests of study/ (issue 13).
