% PLOT_BODE  Exercise 4: Bode diagram of POS(s)/PWM(s), theory and identified plant.
% Writes figures/bode.png of the run (same name as scripts/plot_ex04.py).
%   octave --no-gui --eval "addpath('scripts/octave'); plot_bode"
here = fileparts(mfilename('fullpath'));
addpath(here);
if ~exist('result_folder', 'var')
  result_folder = fullfile(here, '..', '..', 'results', 'ex04_transfer_function');
end
run_data = dofbox_load(result_folder);
d = run_data.data;
fig = dofbox_figure(960, 800);
subplot(2, 1, 1);
semilogx(d.frequency_Hz, d.magnitude_dB, 'b-');
hold on;
names = {'theory'};
if any(isfinite(d.identified_magnitude_dB))
  semilogx(d.frequency_Hz, d.identified_magnitude_dB, 'r--');
  names{end+1} = 'identified';
end
grid on; legend(names);
title('POS(s)/PWM(s) = K / (s (tau s + 1))');
xlabel(dofbox_label(run_data, 'frequency_Hz'));
ylabel(dofbox_label(run_data, 'magnitude_dB', '|POS/PWM|'));
subplot(2, 1, 2);
semilogx(d.frequency_Hz, d.phase_deg, 'b-');
hold on;
if any(isfinite(d.identified_phase_deg))
  semilogx(d.frequency_Hz, d.identified_phase_deg, 'r--');
end
grid on;
xlabel(dofbox_label(run_data, 'frequency_Hz'));
ylabel(dofbox_label(run_data, 'phase_deg'));
dofbox_save_figure(fig, run_data, 'bode');
close(fig);
