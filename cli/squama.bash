# bash completion for squama: the commands, each command's options, the
# run-file keys after --set, and files or folders where an option takes one.
# Everything is read from the program itself (`squama --help`, `squama CMD
# --help`, `squama run --keys`), once per shell, so it never goes stale.
# Installed as share/bash-completion/completions/squama; from the source
# tree: `source cli/squama.bash`.

_squama_cache_commands=""
declare -A _squama_cache_opts
_squama_cache_keys=""

_squama_commands() {
  [ -n "$_squama_cache_commands" ] ||
    _squama_cache_commands=$("$1" --help 2>/dev/null |
      awk '/^commands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^$/ {on = 0}')
  printf '%s\n' $_squama_cache_commands
}

# "--name ARG" per line for command $2 (ARG empty for a flag)
_squama_options() {
  if [ -z "${_squama_cache_opts[$2]:-}" ]; then
    _squama_cache_opts[$2]=$("$1" "$2" --help 2>/dev/null |
      awk '/^options:/ {on = 1; next} on && /^  --/ {
             a = ($2 ~ /^[A-Z]/) ? $2 : ""; sub(/,$/, "", $1); print $1, a }')
  fi
  printf '%s\n' "${_squama_cache_opts[$2]}"
}

_squama_keys() {
  [ -n "$_squama_cache_keys" ] ||
    _squama_cache_keys=$("$1" run --keys 2>/dev/null | awk 'NR > 1 && $1 ~ /\./ {print $1}')
  printf '%s\n' $_squama_cache_keys
}

_squama() {
  local sq=${COMP_WORDS[0]} cur=${COMP_WORDS[COMP_CWORD]} prev=""
  [ "$COMP_CWORD" -gt 0 ] && prev=${COMP_WORDS[COMP_CWORD - 1]}
  COMPREPLY=()
  if [ "$COMP_CWORD" -eq 1 ]; then
    mapfile -t COMPREPLY < <(compgen -W "$(_squama_commands "$sq") --help --version" -- "$cur")
    return
  fi
  local cmd=${COMP_WORDS[1]}
  if [ "$cmd" = help ]; then
    [ "$COMP_CWORD" -eq 2 ] &&
      mapfile -t COMPREPLY < <(compgen -W "$(_squama_commands "$sq")" -- "$cur")
    return
  fi
  # the value of an option that takes one
  if [[ $prev == --* ]]; then
    local arg
    arg=$(_squama_options "$sq" "$cmd" | awk -v o="$prev" '$1 == o {print $2}')
    case "$prev:$arg" in
      --set:*)
        compopt -o nospace 2>/dev/null
        mapfile -t COMPREPLY < <(compgen -W "$(_squama_keys "$sq")" -S = -- "$cur")
        return ;;
      --integrator:*) mapfile -t COMPREPLY < <(compgen -W "rk4 rkf45 rk8pd implicit auto" -- "$cur"); return ;;
      --body:*) mapfile -t COMPREPLY < <(compgen -W "scale pillar" -- "$cur"); return ;;
      --defaults:*) mapfile -t COMPREPLY < <(compgen -W "engagement glass_arm load_cell belly" -- "$cur"); return ;;
      *:DIR) mapfile -t COMPREPLY < <(compgen -d -- "$cur"); return ;;
      *:FILE*) mapfile -t COMPREPLY < <(compgen -f -- "$cur"); return ;;
      *:?*) return ;; # a number or a list: nothing to offer
    esac
  fi
  if [[ $cur == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "$(_squama_options "$sq" "$cmd" | awk '{print $1}')" -- "$cur")
    return
  fi
  # positional arguments: files (run files, tables) for most commands,
  # result folders for plot, draw and animate
  case "$cmd" in
    plot|draw|animate) mapfile -t COMPREPLY < <(compgen -d -- "$cur") ;;
    *) compopt -o filenames 2>/dev/null
       mapfile -t COMPREPLY < <(compgen -f -- "$cur") ;;
  esac
}
complete -F _squama squama
