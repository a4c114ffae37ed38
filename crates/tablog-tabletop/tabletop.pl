% library(tabletop): perceive and act on the simulated robot tabletop.
%
% The tt_* builtins (tt_object/1, tt_shape/2, tt_pos/3, tt_rel_dist/3, tt_rel_ori/3,
% tt_contact/2, tt_disp_mag/2, tt_disp_ori/2, tt_touched/2, tt_last_action/1, tt_step/1,
% tt_act/1, tt_imagine/2) are implemented in Rust (src/tabletop/builtins.rs); the scene comes
% from the program's scene_object(Name, Shape, X, Y) facts (cm). When actions happen during
% grounding is documented in src/tabletop.rs and ARCHITECTURE.md.
%
% This file names the atoms the builtins answer with, and adds a few derived predicates.
'$tabletop_atoms'([cube, cylinder, tap, push, grasp, insert, disp_mag, disp_ori, contact]).

% The eight 45-degree orientation clusters, centred on the axes (x right, y away).
tt_sector_name(1, right).
tt_sector_name(2, right_away).
tt_sector_name(3, away).
tt_sector_name(4, left_away).
tt_sector_name(5, left).
tt_sector_name(6, left_near).
tt_sector_name(7, near).
tt_sector_name(8, right_near).

% An object the last action moved by at least 1 cm.
tt_moved(O) :- tt_disp_mag(O, M), M > 1.
