% PLOT_STEP  Exercise 6 (handout 5.4.2.2.1): the measured position steps of every
% amplitude, normalised, with ex05's linear prediction and the prediction with the PWM
% limit. Writes figures/step_responses.png (as scripts/plot_ex06.py).
%   octave --no-gui --eval "addpath('scripts/octave'); plot_step"
here = fileparts(mfilename('fullpath'));
addpath(here);
if ~exist('result_folder', 'var')
  result_folder = fullfile(here, '..', '..', 'results', 'ex06_step_response');
end
run_data = dofbox_load(result_folder);
d = run_data.data;
amps = unique(d.amplitude_counts);
colors = lines(numel(amps));
fig = dofbox_figure(1080, 720);
hold on;
names = {};
for i = 1:numel(amps)
  sel = d.amplitude_counts == amps(i);
  t = d.tick_time_s(sel);
  y = d.position_counts(sel);
  target = d.setpoint_counts(sel);
  target = target(1);
  start = y(1);
  stairs(t, (y - start) / (target - start), 'color', colors(i, :));
  names{end+1} = sprintf('%g counts measured', amps(i));
  plot(t, (d.predicted_saturating_counts(sel) - start) / (target - start), ':', 'color', colors(i, :));
  names{end+1} = sprintf('%g counts, PWM-limit prediction', amps(i));
  if i == 1
    plot(t, (d.predicted_linear_counts(sel) - start) / (target - start), 'k--', 'linewidth', 1.5);
    names{end+1} = 'ex05 linear prediction';
  end
end
xlim([-0.01 0.3]);
grid on;
legend(names, 'location', 'southeast');
title('Closed-loop position steps, normalised');
xlabel(dofbox_label(run_data, 'tick_time_s', 'time since the step tick'));
ylabel('(position - start) / step [-]');
dofbox_save_figure(fig, run_data, 'step_responses');
close(fig);
