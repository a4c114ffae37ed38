1/3::h(tap); 1/3::h(push); 1/3::h(grasp).
query(h(tap)). query(h(grasp)).
