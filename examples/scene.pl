% A tabletop scene for `tablog sim` and library(tabletop): three objects, positions in cm.
% Frame: x = the robot's right, y = away from the robot, origin at the table's centre.
%
%   tablog sim examples/scene.pl --do "push(o1)" --render out.svg
%   tablog sim examples/scene.pl --do "tap(o2)" --do "push(o1)" --do "grasp(o2)" --render seq.svg
scene_object(o1, cube, 0, 0).
scene_object(o2, cylinder, 0, 9).
scene_object(o3, cube, -15, 2).
