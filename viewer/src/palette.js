// Colours of actions, set-points, module status and event kinds.

// One colour per option (action or set-point index); no reds or magentas,
// which mean faults.
export const OPTION_COLOURS = ['#4e79a7', '#f28e2b', '#59a14f', '#edc948', '#76b7b2', '#9c755f', '#bab0ac', '#2f4b7c'];
export const ACTION_COLOURS = { HomeStop: '#9aa3ad', RightRotate: '#f28e2b', LeftRotate: '#4e79a7' };
export const STATUS_COLOURS = { fault: '#e0119d', failed: '#202020' };
export const NEUTRAL = '#c8ccd2';
export const LINK = '#3a3a3a';

export const EVENT_COLOURS = {
  FAULT: '#e0119d', REACTIVATION: '#2ca02c', RECONFIGURATION: '#1f77b4', FALL: '#d62728',
  PHYSICS_FAILURE: '#d62728', FMU_FAILURE: '#202020', END: '#555555',
  RECONF_START: '#1f77b4', RECONF_STEP: '#7fb2de', RECONF_DONE: '#1f77b4', RECONF_FAILED: '#d62728',
  LATCH: '#16a34a',
};
export const EVENT_DEFAULT = '#8c564b';

// Which actuator colours each part, by part count: ATRON hemispheres both
// show the centre joint; an M-TRAN's blocks show their own hinge, its link none.
export const PART_ACTUATOR = { 2: [0, 0], 3: [0, null, 1] };

export function optionColour(layout, option) {
  if (option < 0) return NEUTRAL;
  if (layout.kind === 'actions') return ACTION_COLOURS[layout.options[option]] || NEUTRAL;
  return OPTION_COLOURS[option % OPTION_COLOURS.length];
}
