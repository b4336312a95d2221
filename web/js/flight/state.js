// The state of the flight shown at a time, read from its events (the 3D view, the thrust bars and
// the "move to" target draw it).
/**
 * What the events say about a time t: each rotor's effectiveness (faults, scheduled or
 * commanded), what fault detection concluded of each (λ̂, null where it found nothing) and the
 * last "move to" target. Event details are the server's text ("rotor 3 effectiveness 0
 * (allocator informed)", "fault detected: rotor 3, λ̂ = 0.02 at t = 30.11 s", "rotor 3: λ̂ = 0.50
 * at t = 30.20 s", "x 1 m, y 1 m, z 2 m, psi 0 rad over 2 s").
 */
export function stateFromEvents(events, t) {
  const eff = [1, 1, 1, 1, 1, 1, 1, 1];
  const detected = [null, null, null, null, null, null, null, null];
  let target = null;
  for (const e of events) {
    if (!(e.t <= t + 1e-9)) continue;
    if (e.kind === 'fault') {
      const m = /rotor (\d) effectiveness ([-+0-9.eE]+)/.exec(e.detail ?? '');
      if (m) eff[Number(m[1]) - 1] = Number(m[2]);
    } else if (e.kind === 'fault_detected' || e.kind === 'fault_estimate') {
      const m = /rotor (\d)[,:] λ̂ = ([-+0-9.eE]+)/.exec(e.detail ?? '');
      // λ̂ = 1: an isolation moved to the rotor's coaxial partner gave this one back.
      if (m) detected[Number(m[1]) - 1] = Number(m[2]) < 1 ? Number(m[2]) : null;
    } else if (e.kind === 'setpoint') {
      const m = /x ([-+0-9.eE]+) m, y ([-+0-9.eE]+) m, z ([-+0-9.eE]+) m/.exec(e.detail ?? '');
      if (m) target = { x: Number(m[1]), y: Number(m[2]), z: Number(m[3]) };
    }
  }
  return { eff, detected, target };
}
