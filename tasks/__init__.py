"""The Astribot Suite tasks (installed as `astribot_gym.tasks`)."""
