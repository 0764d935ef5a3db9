# Mutants that cannot change what any caller sees, each with its reason.
# key: the campaign's key without the "#occurrence" suffix (file::function::
# operator::the source line, blanks collapsed::original -> replacement), so
# an entry survives edits elsewhere and covers identical lines of its function.
- key: "controller_fmu/learner/gl_cpg.c::gl_cpg_clip::ror::o.amplitude = o.amplitude < 0 ? 0 : (o.amplitude > room ? room : o.amplitude);::> -> >="
  reason: at amplitude == room both branches give room
