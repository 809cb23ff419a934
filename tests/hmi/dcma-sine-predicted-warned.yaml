# The operator's screen's connection case: dcma-sine-predicted with the clearance monitor warning
# only. Over the links the monitor retreats this deployment at about 120 s (the closing judged on
# the predicted target), where the single-process run connects; the case is about the screen.
name: dcma-sine-predicted-warned
description: DCMA sine connection, predicted reference, clearance warnings only (the screen's test)
base: dcma-sine-predicted
procedure: {clearance_stops: false}
