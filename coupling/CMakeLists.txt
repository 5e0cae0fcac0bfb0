# coupling: homogenization operator and REV material point (issue 3, FE2 issue).
