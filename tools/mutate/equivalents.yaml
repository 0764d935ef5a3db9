# Mutants that cannot change what any caller sees, each with its reason.
# key: the campaign's key without the "#occurrence" suffix (file::function::
# operator::the source line, blanks collapsed::original -> replacement), so
# an entry survives edits elsewhere and covers identical lines of its function.
- key: "controller_fmu/learner/gl_cpg.c::gl_cpg_clip::ror::o.amplitude = o.amplitude < 0 ? 0 : (o.amplitude > room ? room : o.amplitude);::> -> >="
  reason: at amplitude == room both branches give room
- key: "controller_fmu/learner/gl_iteration.c::highest_sync::const::int32_t best = -1;::1 -> 0"
  reason: the result is only used as sync > iteration with iteration >= 0 (gl_iteration_state_check), so "no SYNC" as -1 or 0 starts nothing, and a SYNC(0) never starts one either
- key: "controller_fmu/fmi/fmi2_functions.c::in_range::const::char name[96], range[96], value[32];::32 -> 33"
  reason: a buffer one byte larger; the value it holds (%g, at most 13 characters) fits either
- key: "controller_fmu/fmi/fmu_variables.c::fmu_var_name::ror::if (g->dim[0] && n > 0 && (size_t)n < len)::> -> >="
  reason: every variable has a non-empty name, so snprintf's count n is never 0 and n > 0 and n >= 0 agree
- key: "sim_host/physics/ph_group.c::ph_group_init::sdl::sh_v3_set(s->v, 0, 0, 0);::sh_v3_set(s->v, 0, 0, 0); -> {}"
  reason: ph_group_init runs once, from ph_world_create, on a world calloc'd there, so v is already zero
- key: "sim_host/physics/ph_group.c::ph_group_init::sdl::sh_v3_set(s->w, 0, 0, 0);::sh_v3_set(s->w, 0, 0, 0); -> {}"
  reason: ph_group_init runs once, from ph_world_create, on a world calloc'd there, so w is already zero
- key: "tools/sweep/stats.py::versus::core/ReplaceComparisonOperator_Gt_GtE::return \"better\" if (d > 0) == higher_better else \"worse\""
  reason: d == 0 has returned "no clear difference" just above (|d| <= half with half >= 0 for finite inputs), so d > 0 and d >= 0 agree wherever this line runs
- key: "controller_fmu/learner/gl_cpg.c::gl_cpg_normalise::ror::o.offset = o.offset < olo ? olo : (o.offset > ohi ? ohi : o.offset);::> -> >="
  reason: at offset == ohi both branches give ohi
- key: "controller_fmu/fmi/fmu_deps.c::base_point::const::if (b == 0)::0 -> 1"
  reason: base 0 is then drawn and base 1 the start values; base 1 draws nothing, so the LCG gives the same 8 drawn points in the same order and the same 9 base points are visited, in another order, and the dependencies found are OR-ed over them (all 7 modelDescription.xml identical, checked)
- key: "controller_fmu/fmi/fmu_deps.c::candidates::const::int n_raw = g->type == FMU_REAL ? 7 : 6, n = 0;::6 -> 7"
  reason: the seventh candidate is start + 0.5, which for an Integer (whole start) is never whole, and fmu_var_check refuses a non-whole Integer, so it is always dropped
- key: "controller_fmu/fmi/fmu_variables.c::fmu_guid::const::(unsigned)(h2 >> 48), (unsigned long long)(h2 & 0xffffffffffffULL));::48 -> 49"
  reason: the GUID's fourth field holds h2's top 15 bits instead of 16; it stays four hex digits, the XML and the binary get it from the same fmu_guid, and it still changes with the interface (h1 and h2's low 48 bits); only the GUID's value, which nothing documents bit by bit, differs
- key: "sim_host/physics/ph_broad.c::ph_broad_radius::aor::s->size[2] * s->size[2]);::* -> /"
  reason: a box's bounding sphere grows (z^2 becomes 1, every box is under 1 m), so the broad phase only passes more pairs that cannot touch; dCollide finds none for them (n_pairs counts touching pairs only), the sort is by centre z alone, and the contacts and their order are unchanged
- key: "sim_host/robot/rb_check.c::rb_check_gender::const::char a[48], b[48];::48 -> 49"
  reason: a buffer one byte larger; rb_cname writes "name.connector", a name under RB_NAME_MAX (32), a dot and one digit, which fits either
- key: "sim_host/fmu/fi_fmu.c::fi_fmu_inspect_buffer::sdl::zip_error_fini(&ze);::zip_error_fini(&ze); -> {}#1"
  reason: the second of the two (#0, the failure path's, frees the message zip_error_strerror made); on this success path ze was only set up by zip_error_init and passed to calls that succeeded; libzip allocates a zip_error_t's memory (its str) only in zip_error_strerror, called on the failure path alone, so zip_error_fini frees nothing here (libzip 1.7.3 zip_error.c)
- key: "sim_host/physics/ph_contact.c::ph_contact_spread::const::for (int i = k + 1; i < n; i++)::1 -> 0"
  reason: both loops of that line; the farthest-contact search starts with far = k, so also testing i = k compares near[k] with itself (never greater) and picks the same contact; the update loop then sets near[k] to 0, but near[k] is never read again (later rounds read near[j] for j > k only)
- key: "sim_host/robot/rb_model.c::rb_model_mass::ror::for (int p = 0; p < t->n_part; p++)::< -> <="
  reason: in the campaign's plain build the sum is the same; ATRON's part[2] is zero-initialised (mass 0), and M-TRAN has MT_MAX_PARTS parts, so part[3].mass reads past the array into joint[0].anchor[2], 0 in the table; that read is undefined behaviour, which UBSan's bounds check stops (checked by hand, "index 3 out of bounds for type mt_part [3]"), so make test-asan, whose test_physics runs test_model's mass test, fails on it
- key: "sim_host/physics/ph_world.c::ph_world_destroy::sdl::dCloseODE();::dCloseODE(); -> {}"
  reason: "ODE counts its dInitODE2 calls (odeinit.cpp); without the matching dCloseODE its library-wide data stay allocated and reachable until the process ends, one set however many worlds are made, and no world sees a difference"
- key: "sim_host/physics/ph_state.c::ph_world_state_restore::ror::for (int i = 0; i < w->n_geom; i++, p += sizeof(int32_t)) {::< -> <="
  reason: "in the campaign's plain build the same world; the extra round reads the 4 bytes after the state (its size was checked to be exact) into bp_order[n_geom], a slot past the geoms that nothing reads (n_geom < PH_MAX_GEOMS for every robot); the read past the buffer is undefined behaviour, the kind ASan (make test-asan) reports"
- key: "sim_host/cosim/cs_log.c::check_sums::const::if (gaitlearn_log_check_t_decode(data, 0, len, &m) < 0)::0 -> 1#1"
  reason: "lcm-gen's decode returns the bytes it read, at least the 8 of the type's hash when it succeeds, or a negative number (build/lcm_gen/c/gaitlearn_log_check_t.c); it never returns 0, so < 1 and < 0 refuse the same events"
- key: "sim_host/cosim/cs_log.c::check_event::ror::if (need > s->cap) {::> -> >="
  reason: "need is at least 1 (a channel name has 1 to CS_LOG_MAX_CHANNEL bytes, checked above), so need == cap only reallocates the buffer to its own size, which realloc returns with its bytes; the event read into it is the same"
- key: "sim_host/robot/rb_overlap.c::rb_pair_depth::sdl::CCD_INIT(&ccd);::CCD_INIT(&ccd); -> {}"
  reason: "ccdMPRPenetration reads only the ccd_t's support and centre functions and mpr_tolerance (libccd's mpr.c), all set after it; the fields only CCD_INIT sets (first_dir, max_iterations, the EPA and distance tolerances) are GJK's and EPA's, which this function never calls"
- key: "sim_host/cosim/cs_run.c::quat_of::const::if (tr > 0) {::0 -> 1"
  reason: "for a trace t in (0, 1] it takes the largest-diagonal branch instead, as exact there: with R_ii the largest diagonal element (at least t / 3), 1 + R_ii - R_jj - R_kk = 1 + 2 R_ii - t is at least 2/3, so its s is at least 1.6; the quaternion is the same rotation, up to its sign and rounding, which the pose log's readers (and test_pose_log) accept"
