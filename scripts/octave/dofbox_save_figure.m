function file = dofbox_save_figure(fig, run, name)
% DOFBOX_SAVE_FIGURE  Write figure FIG as <run folder>/figures/NAME.png (120 dpi).
% Refuses axes without both an x and a y label (labels carry the units).
  axes_list = findall(fig, 'type', 'axes');
  for i = 1:numel(axes_list)
    ax = axes_list(i);
    if strcmp(get(ax, 'tag'), 'legend')
      continue;
    end
    if isempty(get(get(ax, 'xlabel'), 'string')) || isempty(get(get(ax, 'ylabel'), 'string'))
      error('dofbox_save_figure: figure ''%s'': every axis needs x and y labels with units', name);
    end
  end
  file = fullfile(run.figures, [name '.png']);
  device = '-dpng';
  if exist('OCTAVE_VERSION', 'builtin') && strcmp(get(fig, '__graphics_toolkit__'), 'gnuplot')
    device = '-dpngcairo';  % gnuplot's own PNG terminal: -dpng would need Ghostscript
  end
  print(fig, file, device, '-r120');
  fprintf('wrote %s\n', file);
end
