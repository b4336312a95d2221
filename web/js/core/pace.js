// The paces offered wherever a run is flown or paced (the launch form, the live commands, a sweep
// case flown again): simulated seconds per wall-clock second, 0 as fast as possible.
export const kPaces = [[0.25, '0.25×'], [0.5, '0.5×'], [1, '1× (real time)'], [2, '2×'], [4, '4×'], [10, '10×'], [0, 'as fast as possible']];

export function fillPaceSelect(select, value) {
  select.replaceChildren(...kPaces.map(([v, label]) => new Option(label, String(v))));
  select.value = String(value);
}
