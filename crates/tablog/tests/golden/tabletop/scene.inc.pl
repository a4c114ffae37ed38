% The scene of the tabletop golden cases (cm): o2 stands 7.5 cm away from o1, o3 far left.
scene_object(o1, cube, 0, 0).
scene_object(o2, cylinder, 0, 7.5).
scene_object(o3, cube, -20, 0).
