% PLOT_PD_DESIGN  Exercise 5: predicted unit step of the quantised PD, the continuous
% design, and the check on the simulated firmware (small and large step).
% Writes figures/pd_step.png (as scripts/plot_ex05.py).
%   octave --no-gui --eval "addpath('scripts/octave'); plot_pd_design"
here = fileparts(mfilename('fullpath'));
addpath(here);
if ~exist('result_folder', 'var')
  result_folder = fullfile(here, '..', '..', 'results', 'ex05_pd_design');
end
run_data = dofbox_load(result_folder);
d = run_data.data;
p = d.parameters;
fig = dofbox_figure(960, 800);
subplot(2, 1, 1);
stairs(d.time_s, d.predicted_unit_step, 'b-');
hold on;
plot(d.time_s, d.continuous_unit_step, 'k--');
stairs(d.time_s, d.small_step_position_counts / p.small_step_counts, 'g-');
stairs(d.time_s, d.large_step_position_counts / p.large_step_counts, 'r-');
plot([0 d.time_s(end)], (1 + p.overshoot_spec_pct / 100) * [1 1], 'm:');
xlim([0 0.3]);
grid on;
legend({'quantised PD, sampled loop', 'continuous design', ...
        sprintf('firmware, %g counts', p.small_step_counts), sprintf('firmware, %g counts', p.large_step_counts), ...
        'overshoot limit'}, 'location', 'southeast');
if ~isempty(run_data.summary)
  title(sprintf('PD: KP %d KpDivPos %d KD %d KdDivPos %d', run_data.summary.results.KP.value, ...
                run_data.summary.results.KpDivPos.value, run_data.summary.results.KD.value, ...
                run_data.summary.results.KdDivPos.value));
end
xlabel(dofbox_label(run_data, 'time_s'));
ylabel('position / step [-]');
subplot(2, 1, 2);
stairs(d.time_s, d.small_step_pwm_pwm, 'g-');
hold on;
stairs(d.time_s, d.large_step_pwm_pwm, 'r-');
xlim([0 0.3]);
grid on;
xlabel(dofbox_label(run_data, 'time_s'));
ylabel(dofbox_label(run_data, 'large_step_pwm_pwm', 'applied PWM'));
dofbox_save_figure(fig, run_data, 'pd_step');
close(fig);
