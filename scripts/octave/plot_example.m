% PLOT_EXAMPLE  Worked example of an Octave/MATLAB plot script: the fake exercise
% ex00_example (a sampled sine written by the C++ tests). Loads data.mat of the run
% and writes figures/position.png, as scripts/plot_example.py does.
%
%   octave --no-gui --eval "run('scripts/octave/plot_example.m')"
%   result_folder = 'results/ex00_example'; plot_example   % another folder
here = fileparts(mfilename('fullpath'));
addpath(here);
if ~exist('result_folder', 'var')
  result_folder = fullfile(here, '..', '..', 'results', 'ex00_example');
end
run_data = dofbox_load(result_folder);
d = run_data.data;

fig = dofbox_figure(960, 720);
subplot(2, 1, 1);
plot(d.time_s, d.position_rad, '.-');
hold on;
legend_text = {'measured'};
if isfield(d, 'parameters') && ~isempty(run_data.summary)
  amplitude = run_data.summary.results.amplitude.value;
  plot([d.time_s(1) d.time_s(end)], [amplitude amplitude], '--', 'color', [0.6 0.6 0.6]);
  legend_text{end+1} = sprintf('amplitude %g rad', amplitude);
  title(sprintf('Example: sine at %g Hz', d.parameters.frequency_Hz));
end
legend(legend_text);
grid on;
xlabel(dofbox_label(run_data, 'time_s'));
ylabel(dofbox_label(run_data, 'position_rad', 'position'));
subplot(2, 1, 2);
plot(d.time_s, d.current_A, 'r');
grid on;
xlabel(dofbox_label(run_data, 'time_s'));
ylabel(dofbox_label(run_data, 'current_A'));
dofbox_save_figure(fig, run_data, 'position');
close(fig);
