// Colours and symbols every view shares, so a rotor, an axis or an event kind looks the same in
// the 3D view, the thrust bars, the plots and the legends. No rotor is red: red means saturated
// (kSaturatedColor) or failed (the fault event's colour).
export const kRotorColors = ['#718096', '#dd6b20', '#d69e2e', '#38a169', '#319795', '#3182ce', '#805ad5', '#d53f8c'];
export const kAxisColors = { x: '#e53e3e', y: '#38a169', z: '#3182ce', psi: '#805ad5', phi: '#dd6b20', theta: '#319795' };
// Event colours are also the text of the event chips, on white: each is dark enough for WCAG's
// 4.5:1 contrast of small text.
export const kEventColors = {
  gust: '#276749', fault: '#c53030', mass: '#6b46c1', variation: '#6b46c1', setpoint: '#2b6cb0',
  pause: '#4a5568', resume: '#4a5568', pace: '#2d3748',
  fault_detected: '#9c4221', fault_estimate: '#9c4221', battery: '#975a16', infeasible: '#9b2c2c',
};
export const kSaturatedColor = '#c53030';
export const kAxisSymbols = { x: 'x', y: 'y', z: 'z', phi: 'φ', theta: 'θ', psi: 'ψ' };
