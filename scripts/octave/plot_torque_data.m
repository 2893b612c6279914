% PLOT_TORQUE_DATA  Exercise 1 (handout 5.3.1): motor torque against the load torque,
% lifting and lowering, with the dry-friction fit; the same data as plot_ex01.py.
%
%   octave --no-gui --eval "result_folder='results/ex01_reducer_efficiency'; run('scripts/octave/plot_torque_data.m')"
here = fileparts(mfilename('fullpath'));
addpath(here);
if ~exist('result_folder', 'var')
  result_folder = fullfile(here, '..', '..', 'results', 'ex01_reducer_efficiency');
end
run_data = dofbox_load(result_folder);
d = run_data.data;
r = d.parameters.reduction_ratio;
mu = run_data.summary.results.mesh_efficiency_lifting.value;
mu_low = run_data.summary.results.mesh_efficiency_lowering.value;
friction = run_data.summary.results.dynamic_friction_Nm.value;
lifting = d.direction > 0;

fig = dofbox_figure(960, 600);
plot(d.output_torque_Nm(lifting), 1e3 * d.motor_torque_Nm(lifting), '.', 'markersize', 3);
hold on;
plot(d.output_torque_Nm(~lifting), 1e3 * d.motor_torque_Nm(~lifting), '.', 'markersize', 3);
x = linspace(min(0, min(d.output_torque_Nm)), max(d.output_torque_Nm), 50);
plot(x, 1e3 * (x / (r * mu) + friction), 'k-');
plot(x, 1e3 * (x * mu_low / r - friction), 'k--');
grid on;
legend({'lifting', 'lowering', sprintf('fit lifting mu = %.3f, M_f = %.3f mN m', mu, 1e3 * friction), ...
        sprintf('fit lowering mu = %.3f', mu_low)}, 'location', 'northwest');
xlabel('output torque A cos(theta) [N m]');
ylabel('motor torque k_M i [mN m]');
title('Exercise 1: motor torque against load torque');
dofbox_save_figure(fig, run_data, 'torque_data');
close(fig);
